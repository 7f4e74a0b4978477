//! The one place a solver is made for a run.

use crate::Result;
use spherode_core::pipeline::Backend;
use spherode_core::{Pipeline, Registry, Solver, World};

/// The solver the pipeline's `sph.backend` names.
///
/// The wgpu solver starts from a world the CPU solver has prepared, so both use the same
/// boundary weights ψ (computed with the pipeline's own density kernel, plugins included).
/// Every run, comparison and benchmark comes through here, so they all time the same solver.
pub fn create_solver(p: &Pipeline, reg: &Registry, world: &mut World) -> Result<Box<dyn Solver>> {
    let mut cpu = spherode_sph::CpuSolver::new(p, reg, world)?;
    if world.step == 0 {
        cpu.prepare(world)?;
    }
    Ok(match p.sph.backend {
        Backend::Cpu => Box::new(cpu),
        Backend::Wgpu => Box::new(spherode_gpu::sph::WgpuSolver::new(p, reg, world)?),
    })
}
