//! Moving mass between neighbours without races: every particle first decides what it gives
//! away and how it splits it (a weight per receiver, summed), then every particle gathers its
//! shares from its givers. Both passes write only the particle's own entry, so they run on
//! rayon in any order and give the same bits for any thread count.

use super::surface::{is_static, poly6, weight};
use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::{Neighborhoods, Particles, Phase};

/// What the transport passes need besides the particles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TransportSetup {
    /// Support radius (m).
    pub h: f32,
    /// Unit vector along gravity (zero without gravity).
    pub down: Vec3A,
    /// Transport capacity K_c (s/m).
    pub capacity: f32,
    /// How far (m) suspended sediment sinks relative to the water in this step, w_s·dt.
    pub settle_depth: f32,
    /// Particle spacing (m): the descent assumed where no receiver lies below.
    pub spacing: f32,
    /// Share of an eroded increment that goes into suspension.
    pub suspended_fraction: f32,
    /// Grains slower than this may deposit (m/s).
    pub deposition_speed: f32,
    /// Contact distance (m).
    pub contact: f32,
    /// Grains may deposit on walls too.
    pub walls: bool,
    /// Fluid rest density, for the ψ of a deposited grain (kg/m³).
    pub rest_density: f32,
    /// Step (s).
    pub dt: f32,
}

/// How strongly giver `g` (of phase `gp`) sends mass to receiver `r` (of phase `rp`), with
/// `d` = x_r − x_g and `r2` = |d|². Solid → fluid: suspension. Fluid → solid: deposition onto
/// the bed. Fluid → fluid below: settling through the water column.
#[inline]
fn share_weight(gp: Phase, rp: Phase, d: Vec3A, r2: f32, h2: f32, down: Vec3A) -> f32 {
    match (gp, rp) {
        (Phase::Solid, Phase::Fluid) | (Phase::Fluid, Phase::Solid) => weight(r2, h2),
        (Phase::Fluid, Phase::Fluid) => {
            let below = d.dot(down);
            if below > 0.0 {
                weight(r2, h2) * below / r2.sqrt()
            } else {
                0.0
            }
        }
        _ => 0.0,
    }
}

/// Decides what every particle gives away this step.
///
/// Inputs: `spent` (erodible mass each solid loses) and, in `share`, each solid's fluid
/// weight from the erosion pass. Outputs: `out` (mass given), `share` (Σ receiver weights),
/// and for sediment grains `rest` (time resting on the bed after this step, −1 when not
/// resting) and `psi` (their ψ should they deposit).
#[allow(clippy::too_many_arguments)]
pub(crate) fn give_pass(
    p: &Particles,
    nbrs: &Neighborhoods,
    t: &TransportSetup,
    spent: &[f32],
    out: &mut [f32],
    share: &mut [f32],
    rest: &mut [f32],
    psi: &mut [f32],
) {
    let h2 = t.h * t.h;
    (out, share, rest, psi)
        .into_par_iter()
        .enumerate()
        .for_each(|(i, (out, share, rest, psi))| {
            *out = 0.0;
            *rest = -1.0;
            *psi = 0.0;
            match p.phase[i] {
                Phase::Solid => {
                    if spent[i] > 0.0 && *share > 0.0 {
                        *out = t.suspended_fraction * spent[i];
                    }
                }
                Phase::Fluid => {
                    *share = 0.0;
                    let carried = p.sediment[i];
                    if carried <= 0.0 {
                        return;
                    }
                    let capacity = t.capacity * p.velocity[i].length() * p.mass[i];
                    let excess = carried - capacity;
                    if excess <= 0.0 {
                        return;
                    }
                    let xi = p.position[i];
                    let (mut sum, mut descent) = (0.0f32, 0.0f32);
                    for &k in nbrs.of(i) {
                        let k = k as usize;
                        if k == i {
                            continue;
                        }
                        let d = p.position[k] - xi;
                        let r2 = d.length_squared();
                        if r2 > 0.0 && r2 < h2 {
                            let w = share_weight(Phase::Fluid, p.phase[k], d, r2, h2, t.down);
                            sum += w;
                            descent += w * d.dot(t.down).max(0.0);
                        }
                    }
                    if sum > 0.0 {
                        // Moving a share f of the mass down by the receivers' mean descent D
                        // moves its centre down by f·D: f = w_s dt / D sinks it at w_s.
                        let mean_descent = descent / sum;
                        let depth = if mean_descent > 1e-3 * t.spacing {
                            mean_descent
                        } else {
                            t.spacing
                        };
                        *share = sum;
                        *out = excess * (t.settle_depth / depth).min(1.0);
                    }
                }
                Phase::Sediment => {
                    *share = 0.0;
                    if p.velocity[i].length() >= t.deposition_speed {
                        return;
                    }
                    let xi = p.position[i];
                    let c2 = t.contact * t.contact;
                    let mut touching = false;
                    let mut density = poly6(0.0, t.h);
                    for &k in nbrs.of(i) {
                        let k = k as usize;
                        if k == i || !is_static(p.phase[k]) {
                            continue;
                        }
                        let d = p.position[k] - xi;
                        let r2 = d.length_squared();
                        density += poly6(r2, t.h);
                        let bed = p.phase[k] == Phase::Solid || t.walls;
                        // Resting means lying on something: the contact lies below the grain.
                        let under = d.dot(t.down) >= 0.3 * r2.sqrt() || t.down == Vec3A::ZERO;
                        touching |= bed && under && r2 < c2;
                    }
                    if touching {
                        *rest = p.sediment[i].max(0.0) + t.dt;
                        *psi = t.rest_density / density;
                    }
                }
                Phase::Boundary => *share = 0.0,
            }
        });
}

/// Gathers into `gain[i]` the shares particle `i` receives from its givers.
pub(crate) fn gather_pass(
    p: &Particles,
    nbrs: &Neighborhoods,
    h: f32,
    down: Vec3A,
    out: &[f32],
    share: &[f32],
    gain: &mut [f32],
) {
    let h2 = h * h;
    gain.par_iter_mut().enumerate().for_each(|(i, gain)| {
        *gain = 0.0;
        let pi = p.phase[i];
        if !matches!(pi, Phase::Fluid | Phase::Solid) {
            return;
        }
        let xi = p.position[i];
        let mut sum = 0.0f32;
        for &g in nbrs.of(i) {
            let g = g as usize;
            if g == i || out[g] <= 0.0 {
                continue;
            }
            let d = xi - p.position[g];
            let r2 = d.length_squared();
            if r2 > 0.0 && r2 < h2 {
                let w = share_weight(p.phase[g], pi, d, r2, h2, down);
                if w > 0.0 {
                    sum += out[g] * (w / share[g]);
                }
            }
        }
        *gain = sum;
    });
}
