//! The erosion step both models share: an exposed solid particle under shear stress τ loses
//! erodible mass at the rate E(τ)·A, A = spacing², E from the pipeline's erosion law.

use super::params::StressParams;
use super::scratch::Scratch;
use super::surface::{load_on, LoadSetup};
use rayon::prelude::*;
use spherode_core::{ErosionContext, ErosionLaw, Neighborhoods, Particles, Phase};

/// The shear stress τ (Pa) on every exposed solid particle under `stress`'s measure, 0
/// elsewhere; for checking the measure against flows with a known wall stress, calibrating
/// τ_c against a scene and colouring solids by wall shear.
pub fn shear_field(
    p: &Particles,
    nbrs: &Neighborhoods,
    ctx: &ErosionContext,
    stress: &StressParams,
    out: &mut [f32],
) {
    let setup = load_setup(ctx, stress);
    out.par_iter_mut().enumerate().for_each(|(b, tau)| {
        *tau = 0.0;
        if p.phase[b] == Phase::Solid {
            if let Some(load) = load_on(p, nbrs.of(b), b, &setup) {
                *tau = load.shear;
            }
        }
    });
}

fn load_setup(ctx: &ErosionContext, law: &StressParams) -> LoadSetup {
    LoadSetup {
        stress: law.stress,
        h: ctx.h,
        spacing: ctx.spacing,
        viscosity: ctx.viscosity,
        turbulent: ctx.rest_density * law.friction_coefficient,
    }
}

/// Fills `spent[b]` with the erodible mass each solid particle loses in a step of `dt`
/// (never more than it has left) and `fluid_weight[b]` with the Σ weight over its fluid
/// neighbours (0 when it is not exposed); the stress goes to `shear` and the law's rate to
/// `rate`. Other phases get zeros. The law is called once, over every particle.
#[allow(clippy::too_many_arguments)]
pub(crate) fn erosion_pass(
    p: &Particles,
    nbrs: &Neighborhoods,
    ctx: &ErosionContext,
    dt: f32,
    stress: &StressParams,
    law: &dyn ErosionLaw,
    s: &mut Scratch,
) {
    let setup = load_setup(ctx, stress);
    (&mut s.shear[..], &mut s.share[..])
        .into_par_iter()
        .with_min_len(256)
        .enumerate()
        .for_each(|(b, (tau, fw))| {
            *tau = 0.0;
            *fw = 0.0;
            if p.phase[b] != Phase::Solid || p.sediment[b] <= 0.0 {
                return;
            }
            if let Some(load) = load_on(p, nbrs.of(b), b, &setup) {
                *tau = load.shear;
                *fw = load.fluid_weight;
            }
        });
    law.rates(&s.shear, &mut s.rate);
    let area = ctx.spacing * ctx.spacing;
    let (rate, share) = (&s.rate, &s.share);
    s.spent
        .par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(b, spent)| {
            *spent = if share[b] > 0.0 && rate[b] > 0.0 {
                (rate[b] * area * dt).min(p.sediment[b])
            } else {
                0.0
            };
        });
}

/// True when a solid particle that lost `spent` this step has no erodible mass left, so it
/// detaches. A particle that started with none (a non-erodible material) never detaches.
#[inline]
pub(crate) fn spends_all(spent: f32, left_before: f32) -> bool {
    spent > 0.0 && spent >= left_before
}

/// Turns solid particle `b` into a sediment grain at rest: it keeps its mass; its erodible
/// counter becomes the grain's rest timer (0); it stops being a wall for the fluid (ψ = 0).
pub(crate) fn detach(p: &mut Particles, b: usize) {
    p.phase[b] = Phase::Sediment;
    p.sediment[b] = 0.0;
    p.psi[b] = 0.0;
    p.velocity[b] = glam::Vec3A::ZERO;
    p.acceleration[b] = glam::Vec3A::ZERO;
    p.traction[b] = glam::Vec3A::ZERO;
}
