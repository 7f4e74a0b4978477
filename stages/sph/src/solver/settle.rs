//! Damped settling before t = 0: a world relaxed into the discrete equilibrium of the very
//! scheme that will run it.

use super::CpuSolver;
use spherode_core::{Result, Solver, World};

/// Fraction of every dynamic particle's velocity kept after each settling step: an e-fold
/// in about 100 steps. Measured on a 20-layer tank, gentler damping settles closer to rest
/// than 0.95 or 0.8 (which freeze particles before they have found their places).
const KEEP: f32 = 0.99;

impl CpuSolver {
    /// Steps `world` for `seconds` of simulated time with velocities damped after every
    /// step, then zeroes the velocities and resets the clock (time 0, step 0), so the run
    /// starts from rest in equilibrium. A world that has already stepped is left alone.
    pub fn settle(&mut self, world: &mut World, seconds: f64) -> Result<()> {
        if world.step != 0 || seconds <= 0.0 {
            return Ok(());
        }
        let dt0 = world.dt;
        while world.time < seconds {
            self.step(world)?;
            let p = &mut world.particles;
            for (v, ph) in p.velocity.iter_mut().zip(&p.phase) {
                if ph.is_dynamic() {
                    *v *= KEEP;
                }
            }
        }
        let p = &mut world.particles;
        for (v, ph) in p.velocity.iter_mut().zip(&p.phase) {
            if ph.is_dynamic() {
                *v = glam::Vec3A::ZERO;
            }
        }
        world.time = 0.0;
        world.step = 0;
        world.dt = dt0;
        // Forces at the settled state, at rest: what step 0 of the run starts from.
        self.engine.evaluate(&mut world.particles);
        Ok(())
    }
}
