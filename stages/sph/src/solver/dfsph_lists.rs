//! DFSPH's own view of the neighbour lists, built once per set of lists in the same walk
//! that sums the densities: each dynamic particle's fluid neighbours with their V_j ∇W_ij,
//! first in its range of the lists, and the sum of its static neighbours' V_b ∇W_ib as one
//! vector, and the solve's factor α from the same gradients.
//!
//! Walls and solids do not move and have no stiffness, so within a solve their terms are the
//! particle's own κ_i or v_i times that one sum: the Jacobi iterations (a dozen passes a step)
//! walk only the fluid pairs, with no phase test per pair.

use super::config::Config;
use super::density::{pack_sums, state_of, Aux};
use crate::kernels::{sqrt4, SphKernel};
use glam::{BVec4A, Mat4, Vec3A, Vec4};
use rayon::prelude::*;
use spherode_core::{EquationOfState, Neighborhoods, Particles, Phase};

/// The lists' fluid pairs and wall sums.
#[derive(Debug, Default)]
pub(crate) struct FluidLists {
    /// Particle i's fluid neighbours (itself and grains left out) at the start of its range
    /// `nb.offsets[i]..`; the rest of the range is unused. (Packing an index into each
    /// gradient's unused fourth lane saves a fifth of the memory, but the compiler then
    /// multiplies those bits, as a float often a denormal, which some processors do slowly.)
    pub index: Vec<u32>,
    /// V_j ∇W_ij (V_j = m_j/ρ0) beside each entry of `index`.
    pub grad: Vec<Vec3A>,
    /// How many entries of particle i's range are fluid neighbours.
    pub len: Vec<u32>,
    /// Σ_b V_b ∇W_ib over particle i's static neighbours (V_b = ψ_b/ρ0).
    pub wall: Vec<Vec3A>,
    /// DFSPH's factor α_i = 1 / (|Σ_j V_j ∇W_ij|² + Σ_fluid |V_j ∇W_ij|²), all neighbours in
    /// the first sum, only the moving ones in the second (0 where the particle has too few
    /// neighbours to solve for).
    pub factor: Vec<f32>,
    /// What the walk reads of each neighbour, packed just before it
    /// ([`super::density::pack_sums`]).
    pub packed: Vec<Vec4>,
}

impl FluidLists {
    /// Particle i's fluid neighbours and their V_j ∇W_ij.
    #[inline]
    pub fn of(&self, nb: &Neighborhoods, i: usize) -> (&[u32], &[Vec3A]) {
        let start = nb.offsets[i] as usize;
        let end = start + self.len[i] as usize;
        (&self.index[start..end], &self.grad[start..end])
    }
}

/// A pointer a pass writes through from many threads, each into its own particle's range of
/// the lists.
pub(crate) struct Shared<T>(pub *mut T);
// SAFETY: every thread writes a disjoint range (particle i's list entries) of a buffer that
// outlives the parallel loop.
unsafe impl<T> Send for Shared<T> {}
unsafe impl<T> Sync for Shared<T> {}

/// What [`lists_quads`] summed over the whole groups of four of a particle's list.
struct QuadSums {
    /// Entries taken (a multiple of four) and fluid pairs written.
    done: usize,
    kept: usize,
    /// Σ_fluid W, Σ_static ψ W, Σ_fluid V_j ∇W, Σ_fluid |V_j ∇W|², Σ_static V_b ∇W.
    fluid: f32,
    wall_w: f32,
    sum: Vec3A,
    sq: f32,
    wall: Vec3A,
}

/// The density walk's whole groups of four neighbours of particle `i` at `xi`: four
/// [`pack_sums`] records transposed into lanes, one square root and the kernel for the four,
/// fluid and static lanes told apart by the sign of the record's fourth lane; each fluid
/// pair's index and V_j ∇W_ij written at `start + kept`, every lane written and `kept`
/// advanced by the lane's fluid bit (no branch a pair).
///
/// # Safety
/// `index` and `grad` must point to buffers of at least `start + list.len()` entries, of
/// which `start..start + list.len()` no other thread touches.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn lists_quads<K: SphKernel>(
    k: &K,
    i: usize,
    xi: Vec3A,
    list: &[u32],
    packed: &[Vec4],
    inv_rho0: f32,
    start: usize,
    index: &Shared<u32>,
    grad: &Shared<Vec3A>,
) -> QuadSums {
    let whole = list.len() / 4 * 4;
    let (px, py, pz) = (Vec4::splat(xi.x), Vec4::splat(xi.y), Vec4::splat(xi.z));
    let (mut fluid, mut wall_w, mut sq) = (Vec4::ZERO, Vec4::ZERO, Vec4::ZERO);
    let (mut sx, mut sy, mut sz) = (Vec4::ZERO, Vec4::ZERO, Vec4::ZERO);
    let (mut bx, mut by, mut bz) = (Vec4::ZERO, Vec4::ZERO, Vec4::ZERO);
    let mut kept = 0;
    for g in list[..whole].chunks_exact(4) {
        let m = Mat4::from_cols(
            packed[g[0] as usize],
            packed[g[1] as usize],
            packed[g[2] as usize],
            packed[g[3] as usize],
        )
        .transpose();
        let (dx, dy, dz) = (px - m.x_axis, py - m.y_axis, pz - m.z_axis);
        let r2 = dx * dx + dy * dy + dz * dz;
        let r = sqrt4(r2);
        let w = m.w_axis;
        let kw = k.w4(r, r2);
        fluid += Vec4::select(w.cmpgt(Vec4::ZERO), kw, Vec4::ZERO);
        let psi = (-w).max(Vec4::ZERO);
        wall_w += psi * kw;
        let c = k.grad_over_r4(r) * inv_rho0;
        let not_self = BVec4A::new(
            g[0] as usize != i,
            g[1] as usize != i,
            g[2] as usize != i,
            g[3] as usize != i,
        );
        let pair = w.cmpgt(Vec4::ZERO) & not_self;
        let cf = Vec4::select(pair, c * w, Vec4::ZERO);
        let (gx, gy, gz) = (dx * cf, dy * cf, dz * cf);
        sx += gx;
        sy += gy;
        sz += gz;
        sq += gx * gx + gy * gy + gz * gz;
        let cb = c * psi;
        bx += dx * cb;
        by += dy * cb;
        bz += dz * cb;
        let bits = pair.bitmask();
        if bits != 0 {
            let lanes = Mat4::from_cols(gx, gy, gz, Vec4::ZERO).transpose();
            for (n, &j) in g.iter().enumerate() {
                // SAFETY: kept ≤ the entries before this group, so start + kept + n lies
                // below start + list.len(), inside particle i's own range.
                unsafe {
                    *index.0.add(start + kept) = j;
                    *grad.0.add(start + kept) = Vec3A::from_vec4(lanes.col(n));
                }
                kept += ((bits >> n) & 1) as usize;
            }
        }
    }
    let v3 =
        |a: Vec4, b: Vec4, c: Vec4| Vec3A::new(a.element_sum(), b.element_sum(), c.element_sum());
    QuadSums {
        done: whole,
        kept,
        fluid: fluid.element_sum(),
        wall_w: wall_w.element_sum(),
        sum: v3(sx, sy, sz),
        sq: sq.element_sum(),
        wall: v3(bx, by, bz),
    }
}

/// Fills `out` from the lists `nb` at the particles' current positions, and the densities,
/// EOS pressures and `aux` as [`super::density::density_pass`] does, in the same walk of the
/// lists: both need every pair's distance and the density kernel there, and the implicit
/// solvers always want both at once (one walk instead of two saves a tenth of a DFSPH step).
/// Implicit solvers have no mirrored clamp faces, so there are no images to add.
#[allow(clippy::too_many_arguments)]
pub(crate) fn density_and_lists_pass<K: SphKernel>(
    k: &K,
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    eos: &dyn EquationOfState,
    aux: &mut Vec<Aux>,
    out: &mut FluidLists,
) {
    debug_assert!(
        cfg.mirrors.is_none(),
        "implicit solvers mirror no clamp faces"
    );
    let n = p.len();
    aux.resize(n, Aux::default());
    out.index.resize(nb.indices.len(), 0);
    out.grad.resize(nb.indices.len(), Vec3A::ZERO);
    out.len.resize(n, 0);
    out.wall.resize(n, Vec3A::ZERO);
    out.factor.resize(n, 0.0);
    pack_sums(p, &mut out.packed);
    let (index, grad) = (
        Shared(out.index.as_mut_ptr()),
        Shared(out.grad.as_mut_ptr()),
    );
    let packed = &out.packed;
    let (pos, phase, mass) = (&p.position, &p.phase, &p.mass);
    (
        &mut p.density,
        &mut p.pressure,
        &mut aux[..],
        &mut out.len,
        &mut out.wall,
        &mut out.factor,
    )
        .into_par_iter()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, (rho, pr, ax, len, wall, factor))| {
            let (index, grad) = (&index, &grad);
            *len = 0;
            *wall = Vec3A::ZERO;
            *factor = 0.0;
            // Grains are outside the fluid's sums (see `grains`), static particles push with
            // the pressure of the fluid beside them, and only fluid is solved.
            if phase[i] != Phase::Fluid {
                *rho = cfg.rho0;
                *pr = 0.0;
                *ax = Aux::default();
                return;
            }
            let start = nb.offsets[i] as usize;
            let xi = pos[i];
            let list = nb.of(i);
            // SAFETY: the quads write only inside particle i's own range (see there).
            let quads =
                unsafe { lists_quads(k, i, xi, list, packed, 1.0 / cfg.rho0, start, index, grad) };
            let mut kept = quads.kept;
            let (mut fluid, mut wall_w) = (quads.fluid, quads.wall_w);
            let (mut sum, mut sq) = (quads.sum, quads.sq);
            *wall = quads.wall;
            for &j in &list[quads.done..] {
                let j = j as usize;
                let at = packed[j];
                let (d, w) = (xi - Vec3A::from_vec4(at), at.w);
                let r2 = d.length_squared();
                let r = r2.sqrt();
                if w > 0.0 {
                    // Fluid: w = m_j.
                    fluid += k.w(r, r2);
                    if j != i {
                        let g = k.grad(d, r) * (w / cfg.rho0);
                        sum += g;
                        sq += g.length_squared();
                        // SAFETY: start + kept stays inside particle i's own range
                        // [offsets[i], offsets[i+1]), which no other iteration touches,
                        // and both buffers have nb.indices.len() entries.
                        unsafe {
                            *index.0.add(start + kept) = j as u32;
                            *grad.0.add(start + kept) = g;
                        }
                        kept += 1;
                    }
                } else if w < 0.0 {
                    // Wall or solid: w = −ψ_b.
                    let psi_b = -w;
                    wall_w += psi_b * k.w(r, r2);
                    *wall += k.grad(d, r) * (psi_b / cfg.rho0);
                }
            }
            *len = kept as u32;
            let den = (sum + *wall).length_squared() + sq;
            *factor = if den > 1e-6 { 1.0 / den } else { 0.0 };
            *rho = mass[i] * fluid + wall_w;
            (*pr, *ax) = state_of(*rho, mass[i], cfg, eos);
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{CubicSpline, FixedKernel};

    /// The walk four neighbours at a time builds what a plain walk does: every fluid pair in
    /// list order with V_j ∇W_ij, the walls' summed gradient, the densities and factors, to
    /// round-off; itself, grains and walls kept out of the pairs.
    #[test]
    fn four_at_a_time_lists_match_a_plain_walk() {
        let cfg = super::super::test_support::default_config(0.0);
        let k = CubicSpline::new(cfg.h);
        let mut p = super::super::test_support::random_cloud(300, 3.0 * cfg.h, 5, 1.5e-3);
        let mut nb = Neighborhoods::default();
        nb.offsets.push(0);
        for i in 0..p.len() {
            for j in 0..p.len() {
                if (p.position[j] - p.position[i]).length() < cfg.h {
                    nb.indices.push(j as u32);
                }
            }
            nb.offsets.push(nb.indices.len() as u32);
        }
        let eos = crate::eos::Linear::new(crate::eos::LinearParams {
            k: 1000.0,
            clamp_negative: true,
        })
        .unwrap();
        let (mut aux, mut out) = (Vec::new(), FluidLists::default());
        density_and_lists_pass(&k, &nb, &mut p, &cfg, &eos, &mut aux, &mut out);
        let close = |a: f32, b: f32, scale: f32| (a - b).abs() <= 1e-5 * scale.max(1e-9);
        let mut pairs = 0;
        for i in (0..p.len()).filter(|&i| p.phase[i] == Phase::Fluid) {
            let xi = p.position[i];
            let (mut fluid, mut wall_w, mut wall) = (0.0f32, 0.0f32, Vec3A::ZERO);
            let mut want = Vec::new();
            for &j in nb.of(i) {
                let j = j as usize;
                let d = xi - p.position[j];
                let r = d.length();
                match p.phase[j] {
                    Phase::Fluid => {
                        fluid += k.w(r, r * r);
                        if j != i {
                            want.push((j as u32, k.grad(d, r) * (p.mass[j] / cfg.rho0)));
                        }
                    }
                    Phase::Boundary => {
                        wall_w += p.psi[j] * k.w(r, r * r);
                        wall += k.grad(d, r) * (p.psi[j] / cfg.rho0);
                    }
                    _ => {}
                }
            }
            let (index, grad) = out.of(&nb, i);
            assert_eq!(
                index,
                want.iter().map(|w| w.0).collect::<Vec<_>>().as_slice(),
                "{i}"
            );
            for (g, w) in grad.iter().zip(&want) {
                assert!(
                    (*g - w.1).length() <= 1e-5 * w.1.length().max(1e-3),
                    "{i}: {g} vs {}",
                    w.1
                );
            }
            pairs += index.len();
            let rho = p.mass[i] * fluid + wall_w;
            assert!(
                close(p.density[i], rho, rho),
                "{i}: {} vs {rho}",
                p.density[i]
            );
            assert!(
                (out.wall[i] - wall).length() <= 1e-5 * wall.length().max(1e-3),
                "{i}"
            );
        }
        assert!(pairs > 1000, "{pairs} fluid pairs");
    }
}
