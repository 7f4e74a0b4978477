//! Test-only: a plugin whose table has the right version but another layout (as if built
//! from a modified ABI crate), here a shorter table with only kernels. The host must refuse
//! it from the size field alone, without reading past the table's end.

use spherode_plugin_abi::{KernelVTable, ABI_VERSION};
use std::ffi::c_char;

/// A table shaped like an older, kernels-only draft of `PluginInfo`.
#[repr(C)]
pub struct ShortInfo {
    abi_version: u32,
    struct_size: u32,
    name: *const c_char,
    kernels: *const KernelVTable,
    n_kernels: usize,
}

// SAFETY: points only to static data.
unsafe impl Sync for ShortInfo {}

static INFO: ShortInfo = ShortInfo {
    abi_version: ABI_VERSION,
    struct_size: size_of::<ShortInfo>() as u32,
    name: c"bad_size".as_ptr(),
    kernels: std::ptr::null(),
    n_kernels: 0,
};

/// The entry point, returning the short table.
#[unsafe(no_mangle)]
pub extern "C" fn spherode_plugin_entry() -> *const ShortInfo {
    &INFO
}
