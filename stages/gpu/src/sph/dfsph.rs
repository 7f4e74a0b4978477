//! Divergence-free SPH on the device (Bender & Koschier 2015, 2017), the same step as
//! `spherode_sph`'s CPU solver (`solver/dfsph.rs`), encoded with the rest of the step in one
//! submission:
//!
//! 1. non-pressure accelerations (the forces pass with pressure left out), v* = v + dt a;
//! 2. the constant-density solve: warm start, then Jacobi iterations (`dfsph_rate`,
//!    `dfsph_check`, `dfsph_kick`), each checking the mean error on the device;
//! 3. x ← x + dt v*; the clamp walls, grid, densities and factors α at the new positions;
//! 4. the divergence-free solve, the same iterations on the density's rate of change;
//! 5. pressure for output and the constant-density stiffness kept for the next warm start.
//!
//! A solve's stopping test runs on the device, so the host never waits inside a step: the
//! step encodes a number of iteration rounds (half as many again as the last step needed
//! and two more, at least [`MIN_ROUNDS`], at most `max_iterations`), and once `dfsph_check` has marked the solve
//! done, the dispatches after it have no workgroups. The iteration counts come back with
//! the step's figures. Should a solve still be short of its bound when the rounds run out,
//! the step is undone from the copies of its start it made on the device and run again with
//! every round up to `max_iterations`, so the result is always the one the CPU's loop gives.
//!
//! IISPH (Ihmsen et al. 2014) is the same step without the divergence solve, its
//! constant-density solve's passes compiled for the projected update (`SOLVE` 2, see
//! `shaders/dfsph_rate.wgsl`), as `solver/iisph.rs` has it on the CPU.

use super::buffers::{Buffers, STORAGE};
use super::passes::{build, Pass};
use super::shader::KernelSources;
use crate::{checked, GpuContext};
use spherode_core::{Error, Result};
use spherode_sph::pressure::{Dfsph, DfsphParams, Iisph, PressureSolver};

/// The implicit solve a pipeline asks of the device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Implicit {
    /// Iteration bounds, warm start, and whether the divergence solve runs (IISPH's:
    /// never).
    pub params: DfsphParams,
    /// IISPH's relaxation ω; `None` for DFSPH.
    pub iisph_omega: Option<f32>,
}

impl Implicit {
    /// The implicit solve of `solver`; `None` for WCSPH (or a plugin's).
    pub fn of(solver: &dyn PressureSolver) -> Option<Implicit> {
        if let Some(d) = solver.as_any().downcast_ref::<Dfsph>() {
            return Some(Implicit {
                params: d.0,
                iisph_omega: None,
            });
        }
        let i = solver.as_any().downcast_ref::<Iisph>()?.0;
        Some(Implicit {
            params: DfsphParams {
                max_density_error: i.max_density_error,
                min_iterations: i.min_iterations,
                max_iterations: i.max_iterations,
                warm_start: i.warm_start,
                divergence_solver: false,
                min_divergence_iterations: 0,
                ..DfsphParams::default()
            },
            iisph_omega: Some(i.omega),
        })
    }

    /// The registered name, for messages.
    pub fn name(&self) -> &'static str {
        if self.iisph_omega.is_some() {
            "iisph"
        } else {
            "dfsph"
        }
    }
}

/// Bytes of the solves' state: eight words per solve (`DONE`, `ITERATIONS`, `ERROR`,
/// `HIT_MAX`, and IISPH's `LAST` and `HALVINGS` in `shaders/dfsph_solve.wgsl`).
const STATE_BYTES: u64 = 64;
/// Bytes of one solve's indirect dispatch arguments (three dispatches of three words).
const ARGS_BYTES: u64 = 36;

/// Iteration rounds a step encodes at least (per solve).
pub const MIN_ROUNDS: u32 = 4;

/// DFSPH's per-particle arrays and the solves' state.
pub struct DfsphBuffers {
    /// α_i, at the current lists.
    pub factor: wgpu::Buffer,
    /// Stiffness of the constant-density solve (kept as it is between steps: κ does not
    /// depend on dt).
    pub kappa: wgpu::Buffer,
    /// Stiffness of the divergence solve (this step's only: it starts cold).
    pub kappa_v: wgpu::Buffer,
    /// This iteration's increments.
    pub delta: wgpu::Buffer,
    /// Each workgroup's summed error and particle count (`dfsph_rate`).
    pub partials: wgpu::Buffer,
    /// The two solves' state, cleared at the start of every step.
    pub state: wgpu::Buffer,
    /// Host-readable copy of `state`.
    pub state_staging: wgpu::Buffer,
    /// Each solve's indirect dispatch arguments: rate, (unused), kick, three words each.
    pub args: [wgpu::Buffer; 2],
    /// Copies of what a step changes and starts from (positions, velocities and the kept
    /// stiffness), made at its start so a step whose solve ran out of rounds can be run
    /// again: (copy, of the array `Buffers` or this struct holds).
    pub start_of_step: StartOfStep,
}

/// The copies a DFSPH step keeps of its start.
pub struct StartOfStep {
    /// Positions and masses.
    pub pos: wgpu::Buffer,
    /// Velocities.
    pub vel: wgpu::Buffer,
    /// The constant-density solve's kept stiffness (the divergence solve keeps none: it
    /// starts cold).
    pub kappa: wgpu::Buffer,
}

impl DfsphBuffers {
    /// (from, to) pairs that copy the step's start aside (`pos` and `vel` are the solver's).
    pub fn keep<'a>(
        &'a self,
        pos: &'a wgpu::Buffer,
        vel: &'a wgpu::Buffer,
    ) -> [(&'a wgpu::Buffer, &'a wgpu::Buffer); 3] {
        let s = &self.start_of_step;
        [(pos, &s.pos), (vel, &s.vel), (&self.kappa, &s.kappa)]
    }
}

impl DfsphBuffers {
    /// Zeroed arrays for `n` particles.
    pub fn new(ctx: &GpuContext, n: usize) -> Result<DfsphBuffers> {
        checked(ctx, "DFSPH buffers", |d| {
            let zeroed = |label: &str, size: u64| {
                d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: size.max(16),
                    usage: STORAGE,
                    mapped_at_creation: false,
                })
            };
            let n = n as u64;
            DfsphBuffers {
                factor: zeroed("dfsph factor", n * 4),
                kappa: zeroed("dfsph kappa", n * 4),
                kappa_v: zeroed("dfsph kappa_v", n * 4),
                delta: zeroed("dfsph delta", n * 4),
                partials: zeroed("dfsph partials", n.div_ceil(256).max(1) * 8),
                state: zeroed("dfsph state", STATE_BYTES),
                start_of_step: StartOfStep {
                    pos: zeroed("dfsph start pos", n * 16),
                    vel: zeroed("dfsph start vel", n * 16),
                    kappa: zeroed("dfsph start kappa", n * 4),
                },
                args: ["density", "divergence"].map(|which| {
                    d.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(&format!("dfsph {which} solve dispatches")),
                        size: ARGS_BYTES,
                        usage: STORAGE.union(wgpu::BufferUsages::INDIRECT),
                        mapped_at_creation: false,
                    })
                }),
                state_staging: d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("dfsph state (read back)"),
                    size: STATE_BYTES,
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                }),
            }
        })
    }
}

/// The passes of one solve (constant density or divergence).
pub struct SolvePasses {
    /// Starts the solve (and clears the state at the step's first solve).
    warm: Pass,
    /// Turns the kept stiffness into the warm start's increment, where the error at the
    /// start asks for pressure (the constant-density solve only: the divergence solve starts
    /// cold, as on the CPU).
    seed: Option<Pass>,
    rate: Pass,
    check: Pass,
    kick: Pass,
}

impl SolvePasses {
    /// The solve in order: the start, the warm start when it is on (the error at the start,
    /// the seeded increment, its kick), then `rounds` rounds of rate, check and kick, and a
    /// last rate and check.
    pub fn push<'a>(&'a self, out: &mut Vec<&'a Pass>, params: &DfsphParams, rounds: u32) {
        out.push(&self.warm);
        if let (true, Some(seed)) = (params.warm_start, &self.seed) {
            out.extend([&self.rate, seed, &self.kick]);
        }
        for _ in 0..rounds {
            out.extend([&self.rate, &self.check, &self.kick]);
        }
        out.extend([&self.rate, &self.check]);
    }
}

/// What DFSPH adds to a step's passes.
pub struct DfsphPasses {
    /// The factors α at the current grid and densities.
    pub factor: Pass,
    /// v* = v + dt a (non-pressure).
    pub predict: Pass,
    /// x ← x + dt v.
    pub drift: Pass,
    /// The constant-density solve.
    pub density: SolvePasses,
    /// The divergence-free solve, when the pipeline runs it.
    pub divergence: Option<SolvePasses>,
    /// Output pressure, kept stiffness.
    pub finish: Pass,
    /// The solver's parameters (iteration bounds, warm start).
    pub params: DfsphParams,
}

/// The pass names of each solve's variants: start, warm start, rate, check, kick (DFSPH's
/// constant-density solve, its divergence one, IISPH's constant-density one; `shader.rs`
/// compiles each with its `SOLVE`).
const SOLVE_PASSES: [[&str; 5]; 3] = [
    [
        "dfsph_warm_density",
        "dfsph_warm_seed_density",
        "dfsph_rate_density",
        "dfsph_check_density",
        "dfsph_kick_density",
    ],
    [
        "dfsph_warm_divergence",
        "dfsph_warm_seed_divergence", // not built: the divergence solve starts cold
        "dfsph_rate_divergence",
        "dfsph_check_divergence",
        "dfsph_kick_divergence",
    ],
    [
        "dfsph_warm_iisph",
        "dfsph_warm_seed_iisph",
        "dfsph_rate_iisph",
        "dfsph_check_iisph",
        "dfsph_kick_iisph",
    ],
];

impl DfsphPasses {
    /// Compiles the passes of `implicit`'s solves, bound to the solver's buffers `b` and
    /// DFSPH's own `d`.
    pub fn new(
        ctx: &GpuContext,
        k: &KernelSources,
        uniform: &wgpu::Buffer,
        b: &Buffers,
        d: &DfsphBuffers,
        implicit: Implicit,
        n: u32,
    ) -> Result<DfsphPasses> {
        let params = implicit.params;
        let groups = n.div_ceil(256).max(1);
        let make = |name: &'static str, buffers: &[&wgpu::Buffer], workgroups: u32| {
            build(ctx, k, name, uniform, buffers, workgroups)
        };
        let near = [&b.pos, &b.phase, &b.cell_start, &b.cell_count, &b.sorted];
        // Solve 0 (constant density), 1 (divergence) or 2 (IISPH's constant density), on its
        // stiffness and dispatch args.
        let solve = |which: usize, kappa: &wgpu::Buffer| -> Result<SolvePasses> {
            let [warm, seed, rate, check, kick] = SOLVE_PASSES[which];
            let first = which != 1;
            let args = &d.args[usize::from(!first)];
            let mut warm = make(warm, &[kappa, &d.delta, args], groups)?;
            if first {
                // The step's first solve starts both solves' state.
                warm.clear = Some(d.state.clone());
            }
            let mut rate_bufs = near.to_vec();
            rate_bufs.extend([
                &b.vel,
                &b.rho_p,
                &d.factor,
                &d.delta,
                &d.partials,
                &d.state,
                kappa,
            ]);
            let mut kick_bufs = near.to_vec();
            kick_bufs.extend([&b.vel, &d.delta, kappa, &d.state]);
            let indirect = |mut pass: Pass, at: u64| {
                pass.indirect = Some((args.clone(), at));
                pass
            };
            Ok(SolvePasses {
                warm,
                seed: first
                    .then(|| make(seed, &[kappa, &d.delta], groups))
                    .transpose()?,
                rate: indirect(make(rate, &rate_bufs, groups)?, 0),
                // One workgroup, dispatched directly: it writes the arguments it would read.
                check: make(check, &[&d.partials, &d.state, args], 1)?,
                kick: indirect(make(kick, &kick_bufs, groups)?, 24),
            })
        };
        let mut factor_bufs = near.to_vec();
        factor_bufs.push(&d.factor);
        Ok(DfsphPasses {
            factor: make("dfsph_factor", &factor_bufs, groups)?,
            predict: make("dfsph_predict", &[&b.vel, &b.phase, &b.acc], groups)?,
            drift: make("dfsph_drift", &[&b.pos, &b.vel, &b.phase], groups)?,
            density: solve(if implicit.iisph_omega.is_some() { 2 } else { 0 }, &d.kappa)?,
            divergence: if params.divergence_solver {
                Some(solve(1, &d.kappa_v)?)
            } else {
                None
            },
            finish: make(
                "dfsph_finish",
                &[&b.phase, &b.rho_p, &d.kappa, &d.kappa_v],
                groups,
            )?,
            params,
        })
    }
}

/// What the two solves of a step did, as `dfsph_check` left it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveFigures {
    /// Iterations of the constant-density and of the divergence solve.
    pub iterations: [u32; 2],
    /// Their final mean errors.
    pub errors: [f32; 2],
    /// Whether each stopped at `max_iterations` rather than within its bound.
    pub hit_max: [bool; 2],
    /// Whether each solve stopped at all (false: the encoded rounds ran out first).
    pub done: [bool; 2],
}

impl SolveFigures {
    /// The figures from the state's bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<SolveFigures> {
        let words: [u32; 16] =
            bytemuck::try_pod_read_unaligned(bytes.get(..STATE_BYTES as usize).unwrap_or(&[]))
                .map_err(|e| Error::Gpu(format!("DFSPH state: {e}")))?;
        let word = |s: usize, k: usize| words[8 * s + k];
        Ok(SolveFigures {
            iterations: [word(0, 1), word(1, 1)],
            errors: [f32::from_bits(word(0, 2)), f32::from_bits(word(1, 2))],
            hit_max: [word(0, 3) != 0, word(1, 3) != 0],
            done: [word(0, 0) != 0, word(1, 0) != 0],
        })
    }
}
