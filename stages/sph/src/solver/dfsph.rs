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
//! −Σ_j V_j (κ_i + κ_j) ∇W_ij − Σ_b V_b κ_i ∇W_ib: the momentum form with p_i = κ_i ρ_i²/ρ0
//! (the step's pressure sums both solves' stiffnesses, which push with the same kick).
//! Every sum uses the density kernel's gradient, which the solve's factor is built from.

use super::config::Config;
use super::dfsph_lists::FluidLists;
use crate::pressure::DfsphParams;
use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::{Neighborhoods, Particles};

/// The solver's per-particle scratch, reused every step.
#[derive(Debug, Default)]
pub(crate) struct DfsphState {
    /// Stiffness of the constant-density solve, summed over this step's iterations (and the
    /// warm start), kept for the next step's warm start. κ_i = ρ0 p_i/ρ_i² does not depend
    /// on the step: a tank at rest needs the same κ at any dt (keeping dt²κ instead made the
    /// warm start 400× too stiff when the step fell 20×, as it does from a settle's last step
    /// to the run's first).
    pub kappa: Vec<f32>,
    /// Stiffness of the divergence solve (this step's only: that solve starts cold).
    pub kappa_v: Vec<f32>,
    /// This iteration's increments.
    pub delta: Vec<f32>,
    /// The lists' fluid pairs with their V_j ∇W_ij and each particle's wall sum: computed
    /// once per set of lists, read by every iteration.
    pub lists: FluidLists,
    /// Whether lists, densities and factors belong to the particles as they are now.
    pub fresh: bool,
    /// Whether κ may seed the next constant-density solve (false after a resume, or a
    /// reorder that could not carry it).
    pub warm: bool,
    /// The step the kept κ was solved at (0: none yet).
    pub kept_dt: f32,
    /// A warning was printed for hitting `max_iterations`.
    pub warned: bool,
}

/// Fraction of last step's stiffness each solve starts from.
const WARM: f32 = 0.5;

/// v_i −= dt (Σ_j V_j (s_i + s_j) ∇W_ij + s_i Σ_b V_b ∇W_ib) for the stiffnesses `s`, in
/// place (the sum reads stiffnesses and the lists' gradients, never a velocity), and, with
/// `into`, s_i added to the solve's κ_i in the same pass. IISPH kicks with it too.
pub(super) fn kick_pass(
    nb: &Neighborhoods,
    p: &mut Particles,
    lists: &FluidLists,
    s: &[f32],
    dt: f32,
    into: Option<&mut [f32]>,
) {
    let phase = &p.phase;
    let kick = |i: usize, v: &mut Vec3A| {
        let si = s[i];
        let (index, grads) = lists.of(nb, i);
        let mut a = lists.wall[i] * si;
        for (&j, &g) in index.iter().zip(grads) {
            a += g * (si + s[j as usize]);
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
    lists: &FluidLists,
    rho0: f32,
    dt: f32,
    which: Solve,
    delta: &mut [f32],
) -> f64 {
    let (vel, dens) = (&p.velocity, &p.density);
    sum_over_moving(p, delta, |i, d| {
        let r = density_rate(nb, lists, vel, i);
        match which {
            // ρ̃ after the step: now plus dt times the rate; only compression counts.
            Solve::Density => {
                let e = (dens[i] / rho0 + dt * r - 1.0).max(0.0);
                *d = e * lists.factor[i] / (dt * dt);
                e as f64
            }
            // Only compressing motion counts, and only where the fluid is dense.
            Solve::Divergence => {
                let e = if dens[i] >= 0.999 * rho0 {
                    r.max(0.0)
                } else {
                    0.0
                };
                *d = e * lists.factor[i] / dt;
                (e * dt) as f64
            }
        }
    })
}

/// Particle i's normalized density rate r_i = Σ_j V_j (v_i − v_j)·∇W_ij + Σ_b V_b v_i·∇W_ib
/// under the velocities `vel` (walls at rest): what a Jacobi iteration of either solver
/// measures its error by.
#[inline(always)]
pub(super) fn density_rate(nb: &Neighborhoods, lists: &FluidLists, vel: &[Vec3A], i: usize) -> f32 {
    let vi = vel[i];
    let (index, grads) = lists.of(nb, i);
    // Summed by component and reduced once: a dot product per pair is three lanes' worth
    // of shuffles and adds more.
    let mut r = Vec3A::ZERO;
    for (&j, &g) in index.iter().zip(grads) {
        r += (vi - vel[j as usize]) * g;
    }
    vi.dot(lists.wall[i]) + r.element_sum()
}

/// Σ f(i, δ_i) over the dynamic particles, in parallel, each writing its own δ_i (static
/// particles get δ = 0): the shape of every Jacobi iteration's measure.
pub(super) fn sum_over_moving(
    p: &Particles,
    delta: &mut [f32],
    f: impl Fn(usize, &mut f32) -> f64 + Sync,
) -> f64 {
    let phase = &p.phase;
    delta
        .par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .map(|(i, d)| {
            *d = 0.0;
            if phase[i].is_dynamic() {
                f(i, d)
            } else {
                0.0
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

/// What to change when a DFSPH solve stops at `max_iterations` rather than within its bound.
/// Shared with the GPU's warning (IISPH has its own, [`super::iisph::IISPH_ADVICE`]).
pub const DFSPH_ADVICE: &str =
    "raise sph.pressure_solver.params.max_iterations or lower sph.time_step.max_dt";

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
    let (kappa, bound, least) = match which {
        Solve::Density => {
            st.kappa.resize(n, 0.0);
            (
                &mut st.kappa,
                params.max_density_error,
                params.min_iterations,
            )
        }
        Solve::Divergence => {
            st.kappa_v.resize(n, 0.0);
            (
                &mut st.kappa_v,
                params.max_divergence_error,
                params.min_divergence_iterations,
            )
        }
    };
    // Only the constant-density solve starts warm: the divergence solve's one iteration or so
    // a step is the same warm or cold (1.1 a step on the splash scene), and a warm start
    // would cost it two passes more.
    if params.warm_start && st.warm && which == Solve::Density {
        // The iterations only ever add stiffness, so a warm start that overshoots stays in
        // the step (all of last step's: the tank at rest reached 1.6 m/s). Like
        // SPlisHSPlasH's, it starts only the particles the step compresses without pressure,
        // from half last step's stiffness. (Capped at two Jacobi steps of the error now, as
        // it was, it gave a tank at rest almost nothing: the step's own compression is tiny
        // where the pressure holds a column's weight, and the 20-layer tank took 52 iterations
        // a step cold or warm; 23 uncapped.)
        error_pass(nb, p, &st.lists, cfg.rho0, dt, which, &mut st.delta);
        for (x, &d) in kappa.iter_mut().zip(&st.delta) {
            *x = if d > 0.0 { *x * WARM } else { 0.0 };
        }
        kick_pass(nb, p, &st.lists, kappa, dt, None);
    } else {
        kappa.iter_mut().for_each(|x| *x = 0.0);
    }
    let fluid = p.phase.iter().filter(|ph| ph.is_dynamic()).count().max(1) as f64;
    let mut iterations = 0;
    let mut error;
    loop {
        let err_sum = error_pass(nb, p, &st.lists, cfg.rho0, dt, which, &mut st.delta);
        error = (err_sum / fluid) as f32;
        if (iterations >= least && error <= bound) || iterations >= params.max_iterations {
            break;
        }
        kick_pass(nb, p, &st.lists, &st.delta, dt, Some(&mut kappa[..]));
        iterations += 1;
    }
    if iterations >= params.max_iterations && !st.warned {
        st.warned = true;
        eprintln!(
            "warning: dfsph {} solve hit max_iterations = {} (mean error {error:e}, bound {bound:e}); \
             {DFSPH_ADVICE}",
            match which {
                Solve::Density => "constant-density",
                Solve::Divergence => "divergence",
            },
            params.max_iterations
        );
    }
    // The pressure for output is the step's to write (`CpuSolver::implicit_step`), from κ
    // and the densities at the new positions, once: the density pass between overwrites any.
    (iterations, error)
}
