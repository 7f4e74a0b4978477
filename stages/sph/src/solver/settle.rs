//! Damped settling before t = 0: a world relaxed into the discrete equilibrium of the very
//! scheme that will run it.

use super::CpuSolver;
use spherode_core::{Result, Solver, World};

/// Fraction of every dynamic particle's velocity kept after each settling step: an e-fold
/// in about 500 steps (70 ms of the WCSPH tank's). A settled tank's particles still shift
/// into their places long after the sound has died down, and damping hard slows that
/// creep: on the 20-layer tank settled for 2 s and then run undamped for 1 s, 0.998 left
/// 1.1 mm/s rms (7.5 mm/s at the most), 0.99 2–3 mm/s rms, 0.9995 2.5 mm/s (it damps the
/// sound too slowly); 0.95 and 0.8 freeze particles before they have found their places.
const KEEP: f32 = 0.998;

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
        // Forces (and normals) at the settled state, at rest: what step 0 of the run starts
        // from.
        self.engine.evaluate(&mut world.particles);
        self.engine.normals(&mut world.particles);
        Ok(())
    }
}
