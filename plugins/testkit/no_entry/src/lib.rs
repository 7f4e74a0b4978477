//! Test-only: a perfectly good shared library that is not a spherode plugin (it exports no
//! `spherode_plugin_entry`), so the host must refuse it by name.

/// Some exported function, so the library is not empty.
#[unsafe(no_mangle)]
pub extern "C" fn spherode_not_the_entry() -> u32 {
    7
}
