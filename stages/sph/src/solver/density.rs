//! Density by summation (Müller eq. 3) with Akinci et al. 2012 boundary contributions, and
//! pressure from the equation of state.
//!
//! ρ_i = m_i Σ_j W_ij + Σ_b ψ_b W_ib over fluid neighbors j and static neighbors b (for one
//! fluid, all m_j = m_i, the first sum is exactly Σ_j m_j W_ij). Sediment grains are outside
//! these sums (see `grains`): they get ρ0 and no pressure.

use super::config::Config;
use super::mirror::for_each_image;
use crate::kernels::{sqrt4, SphKernel};
use glam::{Mat4, Vec3A, Vec4};
use rayon::prelude::*;
use spherode_core::{EquationOfState, Neighborhoods, Particles, Phase};

/// Per-particle quantities the force loop reads for every neighbor, computed once here so
/// the pair loop does no divisions for them.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Aux {
    /// Volume m/ρ.
    pub vol: f32,
    /// (m/ρ)² p.
    pub vol2p: f32,
}

/// Fills `packed` with each particle's position and, in the fourth lane, its part in the
/// density sums: m_j for fluid, −ψ_b for a wall or solid particle, 0 for a grain (outside the
/// fluid's sums, see `grains`). One 16-byte load a pair, where the position, phase, mass and
/// ψ arrays cost four loads from four places (and a jump on the phase); and four records
/// transpose into lanes.
pub(crate) fn pack_sums(p: &Particles, packed: &mut Vec<Vec4>) {
    packed.resize(p.len(), Vec4::ZERO);
    let (pos, phase, psi, mass) = (&p.position, &p.phase, &p.psi, &p.mass);
    packed
        .par_iter_mut()
        .with_min_len(4096)
        .enumerate()
        .for_each(|(j, out)| {
            let w = match phase[j] {
                Phase::Fluid => mass[j],
                Phase::Sediment => 0.0,
                _ => -psi[j],
            };
            *out = pos[j].extend(w);
        });
}

/// Σ_j W_ij over the fluid and Σ_b ψ_b W_ib over the static particles among particle i's
/// neighbours `list`, from their [`pack_sums`] records: four at a time, one square root for
/// the four, and the lanes told apart by the sign of the record's fourth lane, not a branch.
#[inline(always)]
pub(crate) fn density_sums<D: SphKernel>(
    k: &D,
    xi: Vec3A,
    list: &[u32],
    packed: &[Vec4],
) -> (f32, f32) {
    let whole = list.len() / 4 * 4;
    let (px, py, pz) = (Vec4::splat(xi.x), Vec4::splat(xi.y), Vec4::splat(xi.z));
    let (mut fluid, mut wall) = (Vec4::ZERO, Vec4::ZERO);
    for g in list[..whole].chunks_exact(4) {
        let at = |n: usize| packed[g[n] as usize];
        let m = Mat4::from_cols(at(0), at(1), at(2), at(3)).transpose();
        let (dx, dy, dz) = (px - m.x_axis, py - m.y_axis, pz - m.z_axis);
        let r2 = dx * dx + dy * dy + dz * dz;
        let w = k.w4(sqrt4(r2), r2);
        let is_fluid = m.w_axis.cmpgt(Vec4::ZERO);
        fluid += Vec4::select(is_fluid, w, Vec4::ZERO);
        wall += (-m.w_axis).max(Vec4::ZERO) * w;
    }
    let (mut fluid, mut wall) = (fluid.element_sum(), wall.element_sum());
    for &j in &list[whole..] {
        let at = packed[j as usize];
        let r2 = (xi - Vec3A::from_vec4(at)).length_squared();
        let w = k.w(r2.sqrt(), r2);
        if at.w > 0.0 {
            fluid += w;
        } else if at.w < 0.0 {
            wall -= at.w * w;
        }
    }
    (fluid, wall)
}

/// Fills `density` and `pressure` of every dynamic particle (static ones get ρ0 and 0), and
/// `aux`. `packed` is scratch for [`pack_sums`].
pub(crate) fn density_pass<D: SphKernel>(
    k: &D,
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    eos: &dyn EquationOfState,
    aux: &mut Vec<Aux>,
    packed: &mut Vec<Vec4>,
) {
    aux.resize(p.len(), Aux::default());
    pack_sums(p, packed);
    let packed = &packed[..];
    let (pos, mass, phase) = (&p.position, &p.mass, &p.phase);
    (&mut p.density, &mut p.pressure, &mut aux[..])
        .into_par_iter()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, (rho, pr, ax))| {
            let ph = phase[i];
            // Grains are outside the fluid's sums (see `grains`); static particles push with
            // the pressure of the fluid beside them (see `forces::wall_accel`).
            if ph == Phase::Sediment || !ph.is_dynamic() {
                *rho = cfg.rho0;
                *pr = 0.0;
                *ax = Aux::default();
                return;
            }
            let xi = pos[i];
            let (mut fluid, wall) = density_sums(k, xi, nb.of(i), packed);
            // Clamp faces as mirrors: the images of the fluid neighbours.
            if let Some(near) = cfg.mirrors.and_then(|m| m.near(xi)) {
                for &j in nb.of(i) {
                    let j = j as usize;
                    if phase[j] == Phase::Fluid {
                        for_each_image(&near, pos[j], Vec3A::ZERO, |xm, _| {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{CubicSpline, FixedKernel, Poly6};

    /// The four-at-a-time density walk sums what the plain sums do: W over the fluid, ψ W
    /// over walls, grains left out, for lists of every length (the last partial group too).
    #[test]
    fn four_at_a_time_density_sums_match_the_plain_sums() {
        let h = 0.1f32;
        let p = super::super::test_support::random_cloud(200, 0.3, 11, 2e-3);
        let mut packed = Vec::new();
        pack_sums(&p, &mut packed);
        fn check<K: SphKernel>(k: &K, p: &Particles, packed: &[Vec4]) {
            for i in 0..p.len() {
                let xi = p.position[i];
                let list: Vec<u32> = (0..p.len() as u32)
                    .filter(|&j| (p.position[j as usize] - xi).length() < k.radius())
                    .collect();
                let (mut fluid, mut wall) = (0.0f64, 0.0f64);
                for &j in &list {
                    let j = j as usize;
                    let r = (p.position[j] - xi).length();
                    let w = k.w(r, r * r) as f64;
                    match p.phase[j] {
                        Phase::Fluid => fluid += w,
                        Phase::Boundary => wall += p.psi[j] as f64 * w,
                        _ => {}
                    }
                }
                let (f4, w4) = density_sums(k, xi, &list, packed);
                assert!(
                    (f4 as f64 - fluid).abs() <= 1e-5 * fluid.max(1.0),
                    "{i}: {f4} vs {fluid}"
                );
                assert!(
                    (w4 as f64 - wall).abs() <= 1e-5 * wall.max(1.0),
                    "{i}: {w4} vs {wall}"
                );
            }
        }
        check(&Poly6::new(h), &p, &packed);
        check(&CubicSpline::new(h), &p, &packed);
    }
}
