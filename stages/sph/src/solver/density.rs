//! Density by summation (Müller eq. 3) with Akinci et al. 2012 boundary contributions, and
//! pressure from the equation of state.
//!
//! ρ_i = m_i Σ_j W_ij + Σ_b ψ_b W_ib over fluid neighbors j and static neighbors b (for one
//! fluid, all m_j = m_i, the first sum is exactly Σ_j m_j W_ij). Sediment grains are outside
//! these sums (see `grains`): they get ρ0 and no pressure.

use super::config::Config;
use super::mirror::for_each_image;
use crate::kernels::SphKernel;
use rayon::prelude::*;
use spherode_core::{EquationOfState, Neighborhoods, Particles};

/// Per-particle quantities the force loop reads for every neighbor, computed once here so
/// the pair loop does no divisions for them.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Aux {
    /// Volume m/ρ.
    pub vol: f32,
    /// (m/ρ)² p.
    pub vol2p: f32,
}

/// Fills `density` and `pressure` of every dynamic particle (static ones get ρ0 and 0), and
/// `aux`.
pub(crate) fn density_pass<D: SphKernel>(
    k: &D,
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    eos: &dyn EquationOfState,
    aux: &mut Vec<Aux>,
) {
    aux.resize(p.len(), Aux::default());
    let (pos, mass, phase, psi) = (&p.position, &p.mass, &p.phase, &p.psi);
    (&mut p.density, &mut p.pressure, &mut aux[..])
        .into_par_iter()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, (rho, pr, ax))| {
            let ph = phase[i];
            // Grains are outside the fluid's sums (see `grains`); static particles push with
            // the pressure of the fluid beside them (see `forces::wall_accel`).
            if ph == spherode_core::Phase::Sediment || !ph.is_dynamic() {
                *rho = cfg.rho0;
                *pr = 0.0;
                *ax = Aux::default();
                return;
            }
            let xi = pos[i];
            let (mut fluid, mut wall) = (0.0f32, 0.0f32);
            for &j in nb.of(i) {
                let j = j as usize;
                let r2 = (xi - pos[j]).length_squared();
                let w = k.w(r2.sqrt(), r2);
                match phase[j] {
                    spherode_core::Phase::Fluid => fluid += w,
                    spherode_core::Phase::Sediment => {}
                    _ => wall += psi[j] * w,
                }
            }
            // Clamp faces as mirrors: the images of the fluid neighbours.
            if let Some(near) = cfg.mirrors.and_then(|m| m.near(xi)) {
                for &j in nb.of(i) {
                    let j = j as usize;
                    if phase[j] == spherode_core::Phase::Fluid {
                        for_each_image(&near, pos[j], glam::Vec3A::ZERO, |xm, _| {
                            let r2 = (xi - xm).length_squared();
                            fluid += k.w(r2.sqrt(), r2);
                        });
                    }
                }
            }
            *rho = mass[i] * fluid + wall;
            (*pr, *ax) = state_of(*rho, mass[i], cfg, eos);
        });
}

/// The EOS pressure of a particle of density `rho` and its [`Aux`], from its summed density.
#[inline]
pub(crate) fn state_of(rho: f32, mass: f32, cfg: &Config, eos: &dyn EquationOfState) -> (f32, Aux) {
    let pr = eos.pressure(rho, cfg.rho0);
    let vol = mass / rho;
    (
        pr,
        Aux {
            vol,
            vol2p: vol * vol * pr,
        },
    )
}

/// ψ_b = ρ0 / Σ_k W(x_b − x_k) over static neighbors k (Akinci et al. 2012): the fluid mass a
/// wall particle stands in for, smaller where walls are dense. `nb` must hold the lists of
/// static particles.
pub(crate) fn psi_pass<D: SphKernel>(
    k: &D,
    nb: &Neighborhoods,
    p: &mut Particles,
    rho0: f32,
    wall_weight: f32,
) {
    let (pos, phase) = (&p.position, &p.phase);
    p.psi
        .par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(b, psi)| {
            if phase[b].is_dynamic() {
                *psi = 0.0;
                return;
            }
            let xb = pos[b];
            let mut sum = 0.0f32;
            for &j in nb.of(b) {
                let j = j as usize;
                if !phase[j].is_dynamic() {
                    let r2 = (xb - pos[j]).length_squared();
                    sum += k.w(r2.sqrt(), r2);
                }
            }
            // The calibrated weight is for the flat wall layers it was solved on; a solid's
            // surface keeps Akinci's own (its fluid starts one spacing away).
            let kappa = if phase[b] == spherode_core::Phase::Boundary {
                wall_weight
            } else {
                1.0
            };
            *psi = if sum > 0.0 { kappa * rho0 / sum } else { 0.0 };
        });
}
