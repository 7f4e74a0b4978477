//! spherode-surface: particles to a closed triangle mesh, for tools that render surfaces
//! (Blender, ParaView) rather than particles.
//!
//! The stage kind `surface` ([`SurfaceKind`], trait [`SurfaceReconstructor`]) lives here
//! rather than in spherode-core because only this crate, the run loop and the app use it;
//! its one built-in is [`splashsurf`](crate::splashsurf) (marching cubes over the SPH colour
//! field, by the SPlisHSPlasH group's `splashsurf_lib`). Meshes are written as OBJ or PLY
//! ([`write_mesh`]); [`SurfaceWriter`] names and writes a run's per-frame meshes for both
//! `export.surface` and `spherode surface RUN_DIR`.

mod frames;
mod mesh_io;
mod plugin;
pub mod splashsurf;

pub use frames::{
    estimate_spacing, particle_frames, positions_of, SurfacePhase, SurfaceWriter, WrittenMesh,
    SURFACE_DIR,
};
pub use mesh_io::{format_of, write_mesh};
pub use splashsurf::{Splashsurf, SplashsurfParams};

use glam::Vec3;
use spherode_core::registry::{parse_params, StageKind};
use spherode_core::{Mesh, Pipeline, Registry, Result};

/// Surface reconstructors (kind `surface`), chosen by `export.surface.reconstructor` and
/// `spherode surface --reconstructor`.
#[derive(Debug, Clone, Copy)]
pub struct SurfaceKind;

impl StageKind for SurfaceKind {
    type Object = dyn SurfaceReconstructor;
    const KIND: &'static str = "surface";
}

/// Turns particle positions into a closed triangle mesh around them.
pub trait SurfaceReconstructor: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// The surface of the particles at `positions`, which sit about `spacing` apart (the
    /// scene spacing): triangles wound counter-clockwise seen from outside, with one unit
    /// normal per vertex pointing out. No particles give an empty mesh. `&mut` so a
    /// reconstructor can keep its buffers from one frame to the next.
    fn reconstruct(&mut self, positions: &[Vec3], spacing: f32) -> Result<Mesh>;
}

/// Registers `splashsurf` under kind `surface`, and the hook that registers the
/// reconstructors of plugins loaded later.
pub fn register_builtin(reg: &mut Registry) {
    plugin::register_hook(reg);
    reg.builtin::<SurfaceKind>(
        "splashsurf",
        "marching cubes over the SPH colour field (splashsurf_lib), decimated and Taubin-smoothed, with vertex normals",
        |params| {
            let params = parse_params::<SplashsurfParams>("surface", "splashsurf", params)?;
            Ok(Box::new(Splashsurf::new(params)?))
        },
    );
}

/// Checks that the reconstructor `p.export.surface` names exists and takes its params, so
/// `spherode validate` and the start of a run catch what the first frame would.
pub fn check_pipeline(p: &Pipeline, reg: &Registry) -> Result<()> {
    if let Some(s) = &p.export.surface {
        reg.create::<SurfaceKind>(&s.reconstructor.kind, &s.reconstructor.params)?;
    }
    Ok(())
}
