//! Sediment grains: a parcel of the solid's grains that gravity, buoyancy and drag move
//! through the water, and the bed holds up (see [`crate::setup::GrainSettling`]).
//!
//! Grains are outside the fluid's sums: the water neither pushes them by pressure nor counts
//! them in its density, so a grain heavier than water sinks through it at the settling speed
//! of its grain size instead of resting on the packed fluid beneath (an SPH particle of
//! sediment the size of a fluid particle would sink at millimetres per second). The coupling
//! is one way (the grains' drag does not react on the water), a fair model while sediment is
//! a small share of the mass.

use super::config::Config;
use crate::kernels::SphKernel;
use crate::setup::GrainSettling;
use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::{Neighborhoods, Particles, Phase};

/// The grain numbers the per-particle loop reads.
#[derive(Debug, Clone, Copy)]
pub(crate) struct GrainConfig {
    /// The drag law.
    pub law: GrainSettling,
    /// 1/(1 − W(0) V0): the Shepard sum Σ V_j W_ij of a grain deep in water lacks only the
    /// self term a fluid particle would have, so this scales it to an immersion of 1.
    pub fill_norm: f32,
}

/// Sets the acceleration of every sediment grain for a step of `dt`: gravity less buoyancy,
/// drag toward the Shepard-interpolated water velocity (integrated exactly over the step, so
/// it is stable however short τp is), and contact with static particles (no approach, Coulomb
/// friction). Leaves other particles alone.
pub(crate) fn grain_pass<D: SphKernel>(
    k: &D,
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    grains: &GrainConfig,
    dt: f32,
) {
    let (pos, vel, mass, phase, rho) = (&p.position, &p.velocity, &p.mass, &p.phase, &p.density);
    let law = grains.law;
    let c2 = law.contact * law.contact;
    let g = cfg.gravity;
    p.acceleration
        .par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, acc)| {
            if phase[i] != Phase::Sediment {
                return;
            }
            let (xi, vi) = (pos[i], vel[i]);
            let (mut fill, mut flow) = (0.0f32, Vec3A::ZERO);
            for &j in nb.of(i) {
                let j = j as usize;
                if phase[j] != Phase::Fluid {
                    continue;
                }
                let r2 = (xi - pos[j]).length_squared();
                let w = k.w(r2.sqrt(), r2) * (mass[j] / rho[j]);
                fill += w;
                flow += vel[j] * w;
            }
            let immersion = (fill * grains.fill_norm).min(1.0);
            // dv/dt = g (1 − φ b) + φ (u − v)/τp, solved exactly over the step: v relaxes
            // toward its terminal velocity u + g (1 − φ b) τp/φ at the rate φ/τp, so the
            // terminal speed is w_s for any dt and however short τp is.
            let mut v = if immersion > 1e-3 {
                let water = flow / fill;
                let terminal = water
                    + g * ((1.0 - immersion * law.buoyancy) * law.relaxation_time / immersion);
                let keep = if law.relaxation_time > 0.0 {
                    (-immersion * dt / law.relaxation_time).exp()
                } else {
                    0.0
                };
                terminal + (vi - terminal) * keep
            } else {
                vi + g * dt
            };
            for &j in nb.of(i) {
                let j = j as usize;
                if !phase[j].is_static() {
                    continue;
                }
                let d = xi - pos[j];
                let r2 = d.length_squared();
                if r2 >= c2 || r2 <= 0.0 {
                    continue;
                }
                let n = d / r2.sqrt();
                let vn = v.dot(n);
                if vn < 0.0 {
                    v -= n * vn;
                    let vt = v - n * v.dot(n);
                    let st = vt.length();
                    if st > 0.0 {
                        v -= vt * ((law.friction * -vn).min(st) / st);
                    }
                }
            }
            *acc = (v - vi) / dt;
        });
}
