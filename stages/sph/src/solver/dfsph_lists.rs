//! DFSPH's own view of the neighbour lists, built once per set of lists in the same walk
//! that sums the densities: each dynamic particle's fluid neighbours with their V_j ∇W_ij,
//! first in its range of the lists, and the sum of its static neighbours' V_b ∇W_ib as one
//! vector, and the solve's factor α from the same gradients.
//!
//! Walls and solids do not move and have no stiffness, so within a solve their terms are the
//! particle's own κ_i or v_i times that one sum: the Jacobi iterations (a dozen passes a step)
//! walk only the fluid pairs, with no phase test per pair.

use super::config::Config;
use super::density::{state_of, Aux};
use crate::kernels::SphKernel;
use glam::{Vec3A, Vec4};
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
    /// What the walk reads of each neighbour, packed just before it ([`pack`]).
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

/// Fills `packed` with each particle's position and, in the fourth lane, its part in the
/// sums: m_j for fluid, −ψ_b for a wall or solid particle, 0 for a grain (outside the
/// fluid's sums, see `grains`). One 16-byte load a pair, where the position, phase, mass and
/// ψ arrays cost four loads from four places (and a jump on the phase).
fn pack(p: &Particles, packed: &mut Vec<Vec4>) {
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
    pack(p, &mut out.packed);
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
            let mut kept = 0;
            let (mut fluid, mut wall_w) = (0.0f32, 0.0f32);
            let (mut sum, mut sq) = (Vec3A::ZERO, 0.0f32);
            for &j in nb.of(i) {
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
