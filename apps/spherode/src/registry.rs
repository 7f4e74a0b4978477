//! The registry with every built-in stage and the plugins named on the command line.

use spherode_core::plugin_host;
use spherode_core::Registry;
use std::path::PathBuf;

/// Builds the registry: built-ins from each stage crate, then `--plugin` libraries.
pub fn build(plugins: &[PathBuf]) -> anyhow::Result<Registry> {
    let mut reg = spherode_run::builtin_registry();
    for path in plugins {
        plugin_host::load_plugin(path, &mut reg)?;
    }
    Ok(reg)
}
