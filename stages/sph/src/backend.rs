//! The solver backend as a registry stage: `cpu` here, `wgpu` in spherode-gpu. A backend
//! takes the resolved [`SphSetup`] (so no backend reads the pipeline on its own) and
//! refuses, naming the key, any setting it would not honour.

use crate::setup::SphSetup;
use crate::CpuSolver;
use spherode_core::registry::{parse_params, StageKind};
use spherode_core::{Registry, Result, Solver, World};

/// Solver backends (kind `backend`), chosen by `sph.backend`.
#[derive(Debug, Clone, Copy)]
pub struct BackendKind;

impl StageKind for BackendKind {
    type Object = dyn Backend;
    const KIND: &'static str = "backend";
}

/// Makes a [`Solver`] from a resolved set-up.
pub trait Backend: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Fails, naming the pipeline key, when `setup` asks for something this backend does not
    /// do; `create` calls it first.
    fn check(&self, setup: &SphSetup) -> Result<()>;
    /// The solver for `setup`, with `world` prepared for it (ψ, densities, forces of a
    /// fresh world).
    fn create(&self, setup: SphSetup, world: &mut World) -> Result<Box<dyn Solver>>;
}

/// rayon over particles: every setting is honoured.
#[derive(Debug, Default)]
pub struct CpuBackend;

impl Backend for CpuBackend {
    fn name(&self) -> &str {
        "cpu"
    }

    fn check(&self, _setup: &SphSetup) -> Result<()> {
        Ok(())
    }

    fn create(&self, setup: SphSetup, world: &mut World) -> Result<Box<dyn Solver>> {
        let mut solver = CpuSolver::new(setup);
        solver.prepare(world)?;
        Ok(Box::new(solver))
    }
}

#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

/// Registers `cpu` (kind `backend`).
pub fn register(reg: &mut Registry) {
    reg.builtin::<BackendKind>("cpu", "rayon over particles on the CPU", |p| {
        parse_params::<NoParams>("backend", "cpu", p)?;
        Ok(Box::new(CpuBackend))
    });
}

/// Asks the backend `setup.backend` names whether it honours `setup` (its settings, and for a
/// device the scene's size), so a run, `validate` and a benchmark refuse before the world is
/// built.
pub fn check_backend(setup: &SphSetup, registry: &Registry) -> Result<Box<dyn Backend>> {
    let backend = registry.create::<BackendKind>(&setup.backend, &ron::Value::Unit)?;
    backend.check(setup)?;
    Ok(backend)
}

/// The solver `setup.backend` names, from `registry`, with `world` prepared for it: settled
/// first (`scene.settle`) on the CPU, whatever the backend, so every backend starts from the
/// same equilibrium.
pub fn create_solver(
    setup: SphSetup,
    registry: &Registry,
    world: &mut World,
) -> Result<Box<dyn Solver>> {
    let backend = check_backend(&setup, registry)?;
    settle(&setup.pipeline, registry, world)?;
    backend.create(setup, world)
}

/// Settles a fresh `world` for `scene.settle` seconds with a CPU solver of its own.
pub fn settle(p: &spherode_core::Pipeline, registry: &Registry, world: &mut World) -> Result<()> {
    if p.scene.settle > 0.0 && world.step == 0 {
        let mut cpu = CpuSolver::new(SphSetup::resolve(p, registry)?);
        cpu.prepare(world)?;
        cpu.settle(world, p.scene.settle as f64)?;
    }
    Ok(())
}

/// Resolves `p`, builds its world and a CPU solver prepared for it: the one call tests,
/// benches and examples need when they drive the CPU solver directly.
pub fn cpu_start(
    p: &spherode_core::Pipeline,
    registry: &Registry,
    solids: &[spherode_core::PointCloud],
) -> Result<(World, CpuSolver)> {
    let setup = SphSetup::resolve(p, registry)?;
    let mut world = crate::build_world(&setup, solids)?;
    let mut solver = CpuSolver::new(setup);
    solver.prepare(&mut world)?;
    solver.settle(&mut world, p.scene.settle as f64)?;
    Ok((world, solver))
}
