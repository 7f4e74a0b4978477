//! Implicit incompressible SPH (Ihmsen et al. 2014) on the CPU: the pressure solve of one
//! step, written on DFSPH's lists, gradients and factors (`dfsph_lists`), in the form of
//! Koschier et al.'s SPH tutorial (2019, §4.3).
//!
//! With stiffnesses κ_i = ρ0 p_i/ρ_i², the pressure acceleration is DFSPH's,
//! a^p_i = −Σ_j V_j (κ_i + κ_j) ∇W_ij − κ_i Σ_b V_b ∇W_ib, and the velocities it leaves
//! carry each particle to the normalized density ρ̃_i + dt r_i (r_i the density rate, see
//! [`density_rate`]). The solve asks that density to be 1 where the fluid is compressed:
//! A κ = 1 − ρ̃*, κ ≥ 0. IISPH's diagonal a_ii = −dt² (|Σ_j V_j ∇W_ij + Σ_b V_b ∇W_ib|² +
//! Σ_j |V_j ∇W_ij|²) is 1/(dt² α_i) with DFSPH's factor α_i, and relaxed Jacobi updates
//! κ_i ← max(0, κ_i + ω (ρ̃_i + dt r_i − 1) α_i/dt²) on the *signed* residual: unlike
//! DFSPH's iterations, which only ever add stiffness, this one takes back what overshoots,
//! so it can start from half of the last step's pressure without running the flow ahead.
//! IISPH has no divergence solve: the step ends after the position update.
//!
//! Relaxed Jacobi converges only while ω is small enough for the system, and some systems
//! are poorly conditioned: with Müller's poly6 as the density kernel (whose gradient vanishes
//! between close particles) `bench_32k` at ω = 0.5 hit `max_iterations` and blew up at step
//! 96 (at step 216 with `max_dt` halved). So a residual that grows from one iteration to the
//! next halves ω for the rest of the solve, at most four times; on that scene the run then
//! holds (13.6 iterations a step at 0.3 s, max speed 3.9 m/s, as DFSPH's 4.0), and on the
//! shipped cubic-spline scenes, whose residual falls, nothing changes (the dam breaks give
//! the same bits).

use super::config::Config;
use super::dfsph::{density_rate, kick_pass, sum_over_moving, DfsphState};
use super::dfsph_lists::FluidLists;
use crate::pressure::IisphParams;
use spherode_core::{Neighborhoods, Particles};

/// Fraction of the last step's pressure a warm solve starts from (Ihmsen et al.'s p⁰ = ½ p).
const WARM: f32 = 0.5;

/// One relaxed Jacobi iteration's measure under the current velocities: each dynamic
/// particle's stiffness increment max(0, κ_i + ω e_i α_i/dt²) − κ_i into `delta`, for the
/// signed density error e_i = ρ̃_i + dt r_i − 1; returns the summed residual of the
/// complementarity problem: |e_i| where κ_i > 0, the compression max(e_i, 0) where κ_i = 0.
/// The compression alone reads a warm start that overshoots, which expands the fluid, as
/// converged: with a warm start carried across the settle's 20× fall of the step (before
/// the solver started cold after such a jump) the settled tank reached 1.3 m/s with it and
/// 0.42 m/s with this residual; 0.08 m/s either way with the cold start.
#[allow(clippy::too_many_arguments)]
fn residual_pass(
    nb: &Neighborhoods,
    p: &Particles,
    lists: &FluidLists,
    rho0: f32,
    dt: f32,
    omega: f32,
    kappa: &[f32],
    delta: &mut [f32],
) -> f64 {
    let (vel, dens) = (&p.velocity, &p.density);
    let step = omega / (dt * dt);
    sum_over_moving(p, delta, |i, d| {
        let e = dens[i] / rho0 + dt * density_rate(nb, lists, vel, i) - 1.0;
        let k = kappa[i];
        *d = (k + step * e * lists.factor[i]).max(0.0) - k;
        if k > 0.0 {
            e.abs() as f64
        } else {
            e.max(0.0) as f64
        }
    })
}

/// What to change when the relaxed Jacobi iterations do not converge within the bound (the
/// halving of ω keeps them from diverging; a smaller ω from the start can still save
/// iterations). Shared with the GPU's warning.
pub const IISPH_ADVICE: &str = "lower sph.pressure_solver.params.omega (relaxed Jacobi \
     converges only for an ω small enough for the system: try 0.25), or raise \
     sph.pressure_solver.params.max_iterations or lower sph.time_step.max_dt";

/// The constant-density solve: warm start, then relaxed Jacobi iterations until the mean
/// residual is within `max_density_error` (or `max_iterations`). The velocities leave
/// with the pressure accelerations applied; κ stays for the next step's warm start (as
/// DFSPH's does, so the step's pressure output reads both alike).
/// Returns the iterations taken and the final mean residual.
pub(crate) fn solve(
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    st: &mut DfsphState,
    params: &IisphParams,
    dt: f32,
) -> (u32, f32) {
    let n = p.len();
    st.delta.resize(n, 0.0);
    st.kappa.resize(n, 0.0);
    if params.warm_start && st.warm {
        st.kappa.iter_mut().for_each(|x| *x *= WARM);
        kick_pass(nb, p, &st.lists, &st.kappa, dt, None);
    } else {
        st.kappa.iter_mut().for_each(|x| *x = 0.0);
    }
    let fluid = p.phase.iter().filter(|ph| ph.is_dynamic()).count().max(1) as f64;
    let mut iterations = 0;
    let mut error;
    let mut omega = params.omega;
    let mut last = f32::INFINITY;
    loop {
        let sum = residual_pass(
            nb,
            p,
            &st.lists,
            cfg.rho0,
            dt,
            omega,
            &st.kappa,
            &mut st.delta,
        );
        error = (sum / fluid) as f32;
        // A residual that grew: ω is too large for this system (see the module's doc).
        if error > last && omega > params.omega / 16.0 {
            omega *= 0.5;
        }
        last = error;
        let converged = iterations >= params.min_iterations && error <= params.max_density_error;
        if converged || iterations >= params.max_iterations {
            break;
        }
        kick_pass(nb, p, &st.lists, &st.delta, dt, Some(&mut st.kappa[..]));
        iterations += 1;
    }
    if iterations >= params.max_iterations && !st.warned {
        st.warned = true;
        eprintln!(
            "warning: iisph solve hit max_iterations = {} (mean error {error:e}, bound {:e}); \
             {IISPH_ADVICE}",
            params.max_iterations, params.max_density_error
        );
    }
    (iterations, error)
}
