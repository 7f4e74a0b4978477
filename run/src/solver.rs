//! The one place a solver is made for a run.

use crate::Result;
use spherode_core::{Registry, Solver, World};
use spherode_sph::SphSetup;

/// The solver `setup` names (`sph.backend`, a registry stage), with `world` settled and
/// prepared for it.
///
/// Every run, comparison and benchmark comes through here with a set-up resolved once, so
/// they all time the same solver and no backend reads the pipeline on its own.
pub fn create_solver(
    setup: SphSetup,
    reg: &Registry,
    world: &mut World,
) -> Result<Box<dyn Solver>> {
    Ok(spherode_sph::create_solver(setup, reg, world)?)
}
