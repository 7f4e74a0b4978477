//! Test-only: a plugin built for the *next* ABI version, which the host must refuse before
//! reading anything past the version and size.

use spherode_plugin_abi::{plugin_info, PluginInfo, ABI_VERSION};

static INFO: PluginInfo = {
    let mut info = plugin_info!(name: "next_abi");
    info.abi_version = ABI_VERSION + 1;
    info
};

/// The entry point, reporting `ABI_VERSION + 1`.
#[unsafe(no_mangle)]
pub extern "C" fn spherode_plugin_entry() -> *const PluginInfo {
    &INFO
}
