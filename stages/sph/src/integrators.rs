//! Time integrators: symplectic Euler, leapfrog (kick–drift–kick) and velocity Verlet.
//!
//! Each moves only dynamic particles (fluid and sediment) and calls `forces` once per step;
//! on entry `acceleration` holds the forces at the current state, on return those at the new
//! state (see [`spherode_core::Integrator`]).

use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::registry::{parse_params, IntegratorKind};
use spherode_core::{Integrator, Particles, Registry};
use std::sync::Mutex;

const GRAIN: usize = 1024;

/// Applies `update(i, x, v, a)` to every dynamic particle in parallel: the one loop every
/// scheme's kicks and drifts are made of.
pub(crate) fn for_dynamic(
    p: &mut Particles,
    update: impl Fn(usize, &mut Vec3A, &mut Vec3A, Vec3A) + Sync,
) {
    let phase = &p.phase;
    (&mut p.position, &mut p.velocity, &p.acceleration)
        .into_par_iter()
        .with_min_len(GRAIN)
        .enumerate()
        .for_each(|(i, (x, v, a))| {
            if phase[i].is_dynamic() {
                update(i, x, v, *a);
            }
        });
}

/// v ← v + a·dt, x ← x + v·dt (semi-implicit Euler; first order, symplectic).
#[derive(Debug, Default)]
pub struct SymplecticEuler;

impl Integrator for SymplecticEuler {
    fn name(&self) -> &str {
        "symplectic_euler"
    }

    fn step(&self, p: &mut Particles, dt: f32, forces: &mut dyn FnMut(&mut Particles)) {
        for_dynamic(p, |_, x, v, a| {
            *v += a * dt;
            *x += *v * dt;
        });
        forces(p);
    }
}

/// Kick–drift–kick leapfrog: second order, symplectic, one force evaluation per step.
#[derive(Debug, Default)]
pub struct Leapfrog;

fn half_kick(p: &mut Particles, dt: f32) {
    let h = 0.5 * dt;
    for_dynamic(p, |_, _, v, a| *v += a * h);
}

impl Integrator for Leapfrog {
    fn name(&self) -> &str {
        "leapfrog"
    }

    fn step(&self, p: &mut Particles, dt: f32, forces: &mut dyn FnMut(&mut Particles)) {
        half_kick(p, dt);
        for_dynamic(p, |_, x, v, _| *x += *v * dt);
        forces(p);
        half_kick(p, dt);
    }
}

/// Velocity Verlet with a predicted velocity for velocity-dependent forces:
/// x ← x + v·dt + ½a·dt², v* ← v + a·dt, forces at (x, v*), then v ← v* + ½(a′ − a)·dt.
/// Written from v* rather than from the start-of-step v, so whatever the force evaluation
/// did to the predicted velocity (a clamp wall reflecting it) is kept, as in the other
/// schemes; with nothing reflected it is the textbook v + ½(a + a′)·dt.
#[derive(Debug, Default)]
pub struct VelocityVerlet {
    /// Start-of-step accelerations; reused, never carried across steps.
    scratch: Mutex<Vec<Vec3A>>,
}

impl Integrator for VelocityVerlet {
    fn name(&self) -> &str {
        "velocity_verlet"
    }

    fn step(&self, p: &mut Particles, dt: f32, forces: &mut dyn FnMut(&mut Particles)) {
        let mut a0 = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        a0.clear();
        a0.extend_from_slice(&p.acceleration);
        for_dynamic(p, |_, x, v, a| {
            *x += *v * dt + a * (0.5 * dt * dt);
            *v += a * dt;
        });
        forces(p);
        let a0 = &*a0;
        for_dynamic(p, |i, _, v, a| *v += (a - a0[i]) * (0.5 * dt));
    }
}

#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

/// Registers `symplectic_euler`, `leapfrog` and `velocity_verlet` (kind `integrator`).
pub fn register(reg: &mut Registry) {
    reg.builtin::<IntegratorKind>(
        "symplectic_euler",
        "semi-implicit Euler, first order",
        |p| {
            parse_params::<NoParams>("integrator", "symplectic_euler", p)?;
            Ok(Box::new(SymplecticEuler))
        },
    );
    reg.builtin::<IntegratorKind>("leapfrog", "kick–drift–kick, second order", |p| {
        parse_params::<NoParams>("integrator", "leapfrog", p)?;
        Ok(Box::new(Leapfrog))
    });
    reg.builtin::<IntegratorKind>(
        "velocity_verlet",
        "velocity Verlet with predicted velocity, second order",
        |p| {
            parse_params::<NoParams>("integrator", "velocity_verlet", p)?;
            Ok(Box::new(VelocityVerlet::default()))
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::Phase;

    /// A unit-mass harmonic oscillator x'' = −x, integrated over one period.
    fn oscillate(integ: &dyn Integrator, steps: usize) -> (f32, f32) {
        let mut p = Particles::default();
        p.push(Vec3A::new(1.0, 0.0, 0.0), Vec3A::ZERO, 1.0, Phase::Fluid);
        p.push(Vec3A::new(5.0, 0.0, 0.0), Vec3A::ZERO, 1.0, Phase::Boundary);
        p.acceleration[0] = -p.position[0];
        let dt = 2.0 * std::f32::consts::PI / steps as f32;
        for _ in 0..steps {
            integ.step(&mut p, dt, &mut |p: &mut Particles| {
                p.acceleration[0] = -p.position[0]
            });
        }
        assert_eq!(
            p.position[1],
            Vec3A::new(5.0, 0.0, 0.0),
            "static particles stay"
        );
        (p.position[0].x, p.velocity[0].x)
    }

    #[test]
    fn second_order_schemes_converge_faster() {
        let err = |i: &dyn Integrator, n| {
            let (x, v) = oscillate(i, n);
            ((x - 1.0).powi(2) + v * v).sqrt()
        };
        for i in [&Leapfrog as &dyn Integrator, &VelocityVerlet::default()] {
            let (e1, e2) = (err(i, 100), err(i, 200));
            assert!(e1 < 5e-3 && e1 / e2 > 3.0, "{}: {e1} {e2}", i.name());
        }
        let (e1, e2) = (err(&SymplecticEuler, 100), err(&SymplecticEuler, 200));
        assert!(e1 < 0.1 && e1 / e2 > 1.5, "euler: {e1} {e2}");
    }
}
