//! The erosion law both models share: an exposed solid particle under shear stress τ above
//! the critical stress τ_c loses erodible mass at the rate k·(τ − τ_c)·A, A = spacing².

use super::params::ShearThresholdParams;
use super::surface::{load_on, Load, LoadSetup};
use rayon::prelude::*;
use spherode_core::{ErosionContext, Neighborhoods, Particles, Phase};

/// The shear stress τ (Pa) on every exposed solid particle under `law`'s measure, 0 elsewhere;
/// for calibrating τ_c against a scene and for colouring solids by wall shear.
pub fn shear_field(
    p: &Particles,
    nbrs: &Neighborhoods,
    ctx: &ErosionContext,
    law: &ShearThresholdParams,
    out: &mut [f32],
) {
    let setup = load_setup(ctx, law);
    out.par_iter_mut().enumerate().for_each(|(b, tau)| {
        *tau = 0.0;
        if p.phase[b] == Phase::Solid {
            if let Some(load) = load_on(p, nbrs.of(b), b, &setup) {
                *tau = load.shear;
            }
        }
    });
}

fn load_setup(ctx: &ErosionContext, law: &ShearThresholdParams) -> LoadSetup {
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
/// neighbours (0 when it is not exposed). Other phases get zeros.
pub(crate) fn erosion_pass(
    p: &Particles,
    nbrs: &Neighborhoods,
    ctx: &ErosionContext,
    dt: f32,
    law: &ShearThresholdParams,
    spent: &mut [f32],
    fluid_weight: &mut [f32],
) {
    let area = ctx.spacing * ctx.spacing;
    let setup = load_setup(ctx, law);
    spent
        .par_iter_mut()
        .zip(fluid_weight.par_iter_mut())
        .enumerate()
        .for_each(|(b, (spent, fw))| {
            *spent = 0.0;
            *fw = 0.0;
            if p.phase[b] != Phase::Solid || p.sediment[b] <= 0.0 {
                return;
            }
            if let Some(Load {
                shear,
                fluid_weight,
            }) = load_on(p, nbrs.of(b), b, &setup)
            {
                *fw = fluid_weight;
                let excess = shear - law.critical_stress;
                if excess > 0.0 {
                    *spent = (law.erodibility * excess * area * dt).min(p.sediment[b]);
                }
            }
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
