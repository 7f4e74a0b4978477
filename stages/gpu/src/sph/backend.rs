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
        super::unsupported(setup)
    }

    fn create(&self, setup: SphSetup, world: &mut World) -> Result<Box<dyn Solver>> {
        Ok(Box::new(WgpuSolver::new(setup, world)?))
    }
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
