//! Surface reconstructors from plugins: the host's adapter ([`ForeignSurface`]) as a
//! `surface` stage, registered by a registry hook when a plugin is loaded (core cannot name
//! this crate's kind).

use crate::{SurfaceKind, SurfaceReconstructor};
use glam::Vec3;
use spherode_core::plugin_host::{ForeignSurface, LoadedPlugin, SURFACE_KIND};
use spherode_core::{Mesh, Registry, Result};
use std::sync::Arc;

/// A plugin's reconstructor: one call per frame, its mesh checked by the host.
struct PluginSurface(ForeignSurface);

impl SurfaceReconstructor for PluginSurface {
    fn name(&self) -> &str {
        self.0.name()
    }

    fn reconstruct(&mut self, positions: &[Vec3], spacing: f32) -> Result<Mesh> {
        self.0.reconstruct(positions, spacing)
    }
}

/// Registers `plugin`'s surface reconstructors under [`SurfaceKind`].
fn register_plugin_stages(plugin: &LoadedPlugin, reg: &mut Registry) -> Result<()> {
    for (name, summary) in plugin.stages_of(SURFACE_KIND) {
        let (p, n) = (plugin.clone(), name.clone());
        reg.register::<SurfaceKind>(
            &name,
            &summary,
            plugin.origin(),
            Arc::new(move |params| Ok(Box::new(PluginSurface(p.create_surface(&n, params)?)))),
        )?;
    }
    Ok(())
}

/// Adds the hook that registers plugin surface reconstructors.
pub(crate) fn register_hook(reg: &mut Registry) {
    reg.add_plugin_hook(SURFACE_KIND, Arc::new(register_plugin_stages));
}
