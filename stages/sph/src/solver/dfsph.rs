//! Divergence-free SPH (Bender & Koschier 2015, 2017) on the CPU, one step:
//!
//! 1. (lists, densities and the factors α_i are those of the end of the last step, or are
//!    computed now) non-pressure accelerations (gravity, viscosity, surface tension, wall
//!    friction) give v* = v + dt a;
//! 2. the constant-density solve: Jacobi iterations on stiffnesses κ_i until the density
//!    the velocities would carry the particles to is ρ0 on average within η;
//! 3. x ← x + dt v*; lists, densities and α at the new positions;
//! 4. the divergence-free solve: the same iterations on the density's rate of change, so the
//!    velocity field leaving the step does not compress.
//!
//! Densities are normalized (ρ̃ = ρ/ρ0_i), a neighbour's volume is V_j = m_j/ρ0_j (fluid) or
//! ψ_b/ρ0 (wall and solid, Akinci), and the pressure acceleration of stiffnesses κ is
//! −Σ_j V_j (κ_i + κ_j) ∇W_ij − Σ_b V_b κ_i ∇W_ib: the momentum form with p_i = κ_i ρ_i²/ρ0.
//! Every sum uses the density kernel's gradient, which the solve's factor is built from.

use super::config::Config;
use crate::kernels::SphKernel;
use crate::pressure::DfsphParams;
use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::{Neighborhoods, Particles};

/// The solver's per-particle scratch, reused every step.
#[derive(Debug, Default)]
pub(crate) struct DfsphState {
    /// α_i = 1 / (|Σ_j V_j ∇W_ij|² + Σ_j |V_j ∇W_ij|²).
    pub factor: Vec<f32>,
    /// Stiffness of the constant-density solve, summed over this step's iterations (and the
    /// warm start); dt²·κ is kept for the next step.
    pub kappa: Vec<f32>,
    /// Stiffness of the divergence solve.
    pub kappa_v: Vec<f32>,
    /// This iteration's increments.
    pub delta: Vec<f32>,
    /// V_j ∇W_ij for every entry of the neighbor lists (zero for i itself): computed once per
    /// set of lists, read by every iteration.
    pub grads: Vec<Vec3A>,
    /// Whether lists, densities and factors belong to the particles as they are now.
    pub fresh: bool,
    /// Whether κ (and κ_v) may seed the next solve (false after a reorder or a resume).
    pub warm: bool,
    /// A warning was printed for hitting `max_iterations`.
    pub warned: bool,
}

/// Fraction of last step's stiffness each solve starts from.
const WARM: f32 = 0.5;

/// A pointer the gradient pass writes through from many threads, each into its own
/// particle's range of the lists.
struct Shared(*mut Vec3A);
// SAFETY: every thread writes a disjoint range (particle i's list entries) of one buffer
// that outlives the parallel loop.
unsafe impl Send for Shared {}
unsafe impl Sync for Shared {}

/// Fills `grads` with V_j ∇W_ij (fluid j: V_j = m_j/ρ0_j; static j: ψ_j/ρ0) for every list
/// entry of every dynamic particle.
pub(crate) fn gradient_pass<K: SphKernel>(
    k: &K,
    nb: &Neighborhoods,
    p: &Particles,
    cfg: &Config,
    grads: &mut Vec<Vec3A>,
) {
    grads.resize(nb.indices.len(), Vec3A::ZERO);
    let out = Shared(grads.as_mut_ptr());
    let (pos, phase, psi) = (&p.position, &p.phase, &p.psi);
    (0..p.len())
        .into_par_iter()
        .with_min_len(256)
        .for_each(|i| {
            let out = &out;
            let (start, end) = (nb.offsets[i] as usize, nb.offsets[i + 1] as usize);
            let xi = pos[i];
            for kk in start..end {
                let j = nb.indices[kk] as usize;
                // Grains are outside the fluid's sums (see `grains`): no gradient to or from them.
                let g = if j == i
                    || phase[i] != spherode_core::Phase::Fluid
                    || phase[j] == spherode_core::Phase::Sediment
                {
                    Vec3A::ZERO
                } else {
                    let d = xi - pos[j];
                    let vol = if phase[j].is_dynamic() {
                        p.mass[j] / cfg.rho0
                    } else {
                        psi[j] / cfg.rho0
                    };
                    k.grad(d, d.length()) * vol
                };
                // SAFETY: kk is in particle i's own range [offsets[i], offsets[i+1]), which
                // no other iteration touches, and grads has nb.indices.len() entries.
                unsafe { *out.0.add(kk) = g };
            }
        });
}

/// α of every dynamic particle (0 where it has too few neighbours to solve for).
pub(crate) fn factor_pass(
    nb: &Neighborhoods,
    p: &Particles,
    grads: &[Vec3A],
    factor: &mut Vec<f32>,
) {
    factor.resize(p.len(), 0.0);
    let phase = &p.phase;
    factor
        .par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, a)| {
            *a = 0.0;
            if !phase[i].is_dynamic() {
                return;
            }
            let (start, end) = (nb.offsets[i] as usize, nb.offsets[i + 1] as usize);
            let (mut sum, mut sq) = (Vec3A::ZERO, 0.0f32);
            for kk in start..end {
                let g = grads[kk];
                sum += g;
                if phase[nb.indices[kk] as usize].is_dynamic() {
                    sq += g.length_squared();
                }
            }
            let den = sum.length_squared() + sq;
            *a = if den > 1e-6 { 1.0 / den } else { 0.0 };
        });
}

/// v_i −= dt (Σ_j V_j (s_i + s_j) ∇W_ij + Σ_b V_b s_i ∇W_ib) for the stiffnesses `s`, in
/// place (the sum reads stiffnesses and the lists' gradients, never a velocity), and, with
/// `into`, s_i added to the solve's κ_i in the same pass.
fn kick_pass(
    nb: &Neighborhoods,
    p: &mut Particles,
    grads: &[Vec3A],
    s: &[f32],
    dt: f32,
    into: Option<&mut [f32]>,
) {
    let phase = &p.phase;
    let kick = |i: usize, v: &mut Vec3A| {
        let si = s[i];
        let (start, end) = (nb.offsets[i] as usize, nb.offsets[i + 1] as usize);
        let mut a = Vec3A::ZERO;
        for (&j, g) in nb.indices[start..end].iter().zip(&grads[start..end]) {
            let j = j as usize;
            let sj = if phase[j].is_dynamic() { s[j] } else { 0.0 };
            a += *g * (si + sj);
        }
        *v -= a * dt;
    };
    match into {
        Some(kappa) => (&mut p.velocity[..], kappa)
            .into_par_iter()
            .with_min_len(256)
            .enumerate()
            .for_each(|(i, (v, k))| {
                if phase[i].is_dynamic() {
                    kick(i, v);
                    *k += s[i];
                }
            }),
        None => p
            .velocity
            .par_iter_mut()
            .with_min_len(256)
            .enumerate()
            .for_each(|(i, v)| {
                if phase[i].is_dynamic() {
                    kick(i, v);
                }
            }),
    }
}

/// One Jacobi iteration's measure: each dynamic particle's normalized density rate
/// r_i = Σ_j V_j (v_i − v_j)·∇W_ij + Σ_b V_b v_i·∇W_ib under the current velocities, the error
/// it leaves (the density after the step above ρ0, or the compressing rate where the fluid
/// is dense), its stiffness increment into `delta`; returns the summed error.
#[allow(clippy::too_many_arguments)]
fn error_pass(
    nb: &Neighborhoods,
    p: &Particles,
    grads: &[Vec3A],
    factor: &[f32],
    rho0: f32,
    dt: f32,
    which: Solve,
    delta: &mut [f32],
) -> f64 {
    let (vel, phase, dens) = (&p.velocity, &p.phase, &p.density);
    delta
        .par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .map(|(i, d)| {
            *d = 0.0;
            if !phase[i].is_dynamic() {
                return 0.0;
            }
            let vi = vel[i];
            let (start, end) = (nb.offsets[i] as usize, nb.offsets[i + 1] as usize);
            let mut r = 0.0f32;
            for (&j, g) in nb.indices[start..end].iter().zip(&grads[start..end]) {
                let j = j as usize;
                let vj = if phase[j].is_dynamic() {
                    vel[j]
                } else {
                    Vec3A::ZERO
                };
                r += (vi - vj).dot(*g);
            }
            match which {
                // ρ̃ after the step: now plus dt times the rate; only compression counts.
                Solve::Density => {
                    let e = (dens[i] / rho0 + dt * r - 1.0).max(0.0);
                    *d = e * factor[i] / (dt * dt);
                    e as f64
                }
                // Only compressing motion counts, and only where the fluid is dense.
                Solve::Divergence => {
                    let e = if dens[i] >= 0.999 * rho0 {
                        r.max(0.0)
                    } else {
                        0.0
                    };
                    *d = e * factor[i] / dt;
                    (e * dt) as f64
                }
            }
        })
        .sum()
}

/// Which solve: the constant-density one (on the density the velocities lead to) or the
/// divergence one (on its rate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Solve {
    Density,
    Divergence,
}

/// One solve: warm start, then Jacobi iterations until the mean error is within bound (or
/// `max_iterations`). Returns the iterations taken and the final mean error.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    st: &mut DfsphState,
    params: &DfsphParams,
    dt: f32,
    which: Solve,
) -> (u32, f32) {
    let n = p.len();
    st.delta.resize(n, 0.0);
    let (kappa, bound) = match which {
        Solve::Density => {
            st.kappa.resize(n, 0.0);
            (&mut st.kappa, params.max_density_error)
        }
        Solve::Divergence => {
            st.kappa_v.resize(n, 0.0);
            (&mut st.kappa_v, params.max_divergence_error)
        }
    };
    // κ is kept as dt²κ (density) or dt κ (divergence) between steps, independent of dt.
    let scale = match which {
        Solve::Density => 1.0 / (dt * dt),
        Solve::Divergence => 1.0 / dt,
    };
    if params.warm_start && st.warm {
        for x in kappa.iter_mut() {
            *x *= WARM * scale;
        }
        kick_pass(nb, p, &st.grads, kappa, dt, None);
    } else {
        kappa.iter_mut().for_each(|x| *x = 0.0);
    }
    let fluid = p.phase.iter().filter(|ph| ph.is_dynamic()).count().max(1) as f64;
    let mut iterations = 0;
    let mut error;
    loop {
        let err_sum = error_pass(
            nb,
            p,
            &st.grads,
            &st.factor,
            cfg.rho0,
            dt,
            which,
            &mut st.delta,
        );
        error = (err_sum / fluid) as f32;
        if (iterations >= params.min_iterations && error <= bound)
            || iterations >= params.max_iterations
        {
            break;
        }
        kick_pass(nb, p, &st.grads, &st.delta, dt, Some(&mut kappa[..]));
        iterations += 1;
    }
    if iterations >= params.max_iterations && !st.warned {
        st.warned = true;
        eprintln!(
            "warning: dfsph {} solve hit max_iterations = {} (mean error {error:e}, bound {bound:e}); \
             raise sph.pressure_solver.params.max_iterations or lower sph.time_step.max_dt",
            match which {
                Solve::Density => "constant-density",
                Solve::Divergence => "divergence",
            },
            params.max_iterations
        );
    }
    // Pressure for output (momentum form): p_i = κ_i ρ_i² / ρ0, from the density solve.
    if which == Solve::Density {
        let (dens, phase) = (&p.density, &p.phase);
        for (i, pr) in p.pressure.iter_mut().enumerate() {
            if phase[i].is_dynamic() {
                *pr = kappa[i] * dens[i] * dens[i] / cfg.rho0;
            }
        }
    }
    let keep = match which {
        Solve::Density => dt * dt,
        Solve::Divergence => dt,
    };
    for x in kappa.iter_mut() {
        *x *= keep;
    }
    (iterations, error)
}
