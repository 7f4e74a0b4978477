//! The registry of every built-in stage, for callers that do not load plugins themselves.

use spherode_core::Registry;

/// A registry with the built-ins of every stage crate (samplers, SPH stages, renderers,
/// exporters, surface reconstructors); the app adds `--plugin` libraries to it, the tests use it as it is, so both
/// resolve a pipeline's stage names the same way.
pub fn builtin_registry() -> Registry {
    let mut reg = Registry::new();
    spherode_sampling::register_builtin(&mut reg);
    spherode_sph::register_builtin(&mut reg);
    spherode_gpu::sph::register(&mut reg);
    spherode_render::register_builtin(&mut reg);
    spherode_export::register_builtin(&mut reg);
    spherode_surface::register_builtin(&mut reg);
    reg
}
