//! `wgpu` as a registry backend: the same [`SphSetup`] the CPU reads, uploaded to the
//! device.

use super::WgpuSolver;
use spherode_core::registry::parse_params;
use spherode_core::{Registry, Result, Solver, World};
use spherode_sph::setup::SphSetup;
use spherode_sph::{Backend, BackendKind};

/// wgpu compute shaders; refuses, by key, what its passes do not simulate.
#[derive(Debug, Default)]
pub struct WgpuBackend;

impl Backend for WgpuBackend {
    fn name(&self) -> &str {
        "wgpu"
    }

    fn check(&self, setup: &SphSetup) -> Result<()> {
        super::unsupported(setup)?;
        // The fluid alone must fit the device (walls and the grid are checked, exactly, when
        // the solver is made); without an adapter the solver's creation says so itself.
        match crate::context() {
            Ok(ctx) => super::fits(&ctx.device.limits(), fluid_at_least(setup), 0),
            Err(_) => Ok(()),
        }
    }

    fn create(&self, setup: SphSetup, world: &mut World) -> Result<Box<dyn Solver>> {
        Ok(Box::new(WgpuSolver::new(setup, world)?))
    }
}

/// Fluid particles the scene's blocks make at least (its lattice, before walls and solids).
fn fluid_at_least(setup: &SphSetup) -> usize {
    let scene = &setup.pipeline.scene;
    let s = scene.spacing;
    scene
        .fluid
        .iter()
        .map(|b| {
            let e = (b.max - b.min) / s;
            [e.x, e.y, e.z]
                .iter()
                .map(|x| x.floor().max(0.0) as usize)
                .product::<usize>()
        })
        .sum()
}

#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

/// Registers `wgpu` (kind `backend`).
pub fn register(reg: &mut Registry) {
    reg.builtin::<BackendKind>(
        "wgpu",
        "wgpu compute shaders (any Vulkan, Metal or DX12 adapter)",
        |p| {
            parse_params::<NoParams>("backend", "wgpu", p)?;
            Ok(Box::new(WgpuBackend))
        },
    );
}
