//! The wgpu compute SPH solver: the same scene and physics as the CPU solver, with the grid
//! built by a counting sort on the device (count, three-pass scan, scatter, each cell's
//! slice then ordered by particle index so results are the same on every run) and one
//! thread per particle for density, forces and integration.
//!
//! Particle arrays stay on the device between steps; [`Solver::sync`] copies them back when
//! a frame is written. Every step ends with a reduction on the device (fastest speed,
//! density error, the first particle the blow-up guard would stop at) whose 16 bytes are read
//! back with the step: the time step adapts every step, and a blow-up stops the run at the
//! step it happens, naming the particle.

mod backend;
mod buffers;
mod dfsph;
mod erosion;
mod params;
mod passes;
mod shader;
mod shared;
mod timing;

pub use backend::{register, WgpuBackend};
pub use shared::DeviceParticles;

use buffers::Buffers;
use erosion::DeviceErosion;
use params::Params;
use passes::{Passes, Scheme};
use shader::KernelSources;
use spherode_core::pipeline::PressureForm;
use spherode_core::{Aabb, Error, PhaseTimes, Result, Solver, StepStats, Vec3, World};
use spherode_sph::setup::{BlowUpGuard, SphSetup, TimeStepRule};
use std::time::Instant;

/// Entries in the equation-of-state table (pressure against density).
const EOS_TABLE_LEN: usize = 2048;
/// Most grid cells the solver allocates; beyond it cells grow past h.
const MAX_CELLS: f32 = 16.0e6;

/// SPH on the GPU.
pub struct WgpuSolver {
    ctx: &'static crate::GpuContext,
    buffers: Buffers,
    passes: Passes,
    params: Params,
    dt: f32,
    n: usize,
    time_step: TimeStepRule,
    guard: BlowUpGuard,
    rest_density: f32,
    /// A warning was printed for an implicit solve hitting `max_iterations`.
    warned: bool,
    /// The implicit solver's name, for that warning ("dfsph" or "iisph").
    implicit_name: &'static str,
    /// Whether the pipeline's implicit solve starts warm.
    warm_start: bool,
    /// The step the kept stiffness was solved at (0: none yet).
    kept_dt: f32,
    /// DFSPH iteration rounds the next step encodes per solve (see the `dfsph` module),
    /// and the most it may (`max_iterations`).
    rounds: u32,
    max_rounds: u32,
    /// Whether DFSPH runs its divergence solve (else that solve's state stays unset).
    divergence_solve: bool,
    /// Steps undone and run again because a solve ran out of rounds.
    redone: u64,
    /// Whether the pipeline erodes on the device.
    erodes: bool,
}

impl WgpuSolver {
    /// Uploads `world` and builds the pipelines from `setup`; refuses settings the GPU loop
    /// lacks, naming their keys.
    pub fn new(setup: SphSetup, world: &World) -> Result<WgpuSolver> {
        let erosion = unsupported(&setup)?;
        let ctx = crate::context()?;
        let p = &setup.pipeline;
        let sph = &p.sph;
        let d = p.scene.domain;
        let h = setup.h;
        let rest = sph.rest_density;
        let (rho_lo, rho_hi) = (0.5 * rest, 2.0 * rest);
        let table: Vec<f32> = (0..EOS_TABLE_LEN)
            .map(|k| {
                let rho = rho_lo + (rho_hi - rho_lo) * k as f32 / (EOS_TABLE_LEN - 1) as f32;
                setup.eos.pressure(rho, rest)
            })
            .collect();

        // The grid covers the domain, every particle, and room above an open top.
        let mut bounds = p.scene.domain;
        for x in &world.particles.position {
            bounds.grow(Vec3::from(*x));
        }
        bounds.max.y += p.scene.domain.size().y;
        let bounds = Aabb::new(bounds.min - Vec3::splat(h), bounds.max + Vec3::splat(h));
        let size = bounds.size();
        let cell = h.max((size.x * size.y * size.z / MAX_CELLS).cbrt());
        let dims = (size / cell).ceil().as_uvec3().max(glam::UVec3::ONE);
        let cells = (dims.x * dims.y * dims.z) as usize;
        let n = world.particles.len();
        let dt = if setup.time_step.adaptive {
            world
                .dt
                .clamp(setup.time_step.min_dt, setup.time_step.max_dt)
        } else {
            setup.time_step.dt
        };

        let scheme = Scheme::from_name(setup.integrator.name())
            .expect("unsupported() refused other integrators");
        let implicit = dfsph::Implicit::of(setup.pressure_solver.as_ref());
        let dfsph = implicit.map(|i| i.params);
        let params = Params {
            origin: [bounds.min.x, bounds.min.y, bounds.min.z, cell],
            dims: [dims.x, dims.y, dims.z, cells as u32],
            counts: [
                n as u32,
                cells.div_ceil(256) as u32,
                u32::from(sph.pressure_form == PressureForm::Momentum),
                0,
            ],
            gravity: [sph.gravity.x, sph.gravity.y, sph.gravity.z, dt],
            fluid: [h, rest, sph.viscosity, sph.boundary.friction],
            eos: [rho_lo, rho_hi, EOS_TABLE_LEN as f32, 0.0],
            extra: [
                sph.artificial_viscosity,
                setup.speed_of_sound,
                sph.xsph,
                setup.guard.max_speed,
            ],
            domain_lo: [d.min.x, d.min.y, d.min.z, sph.boundary.restitution],
            domain_hi: [
                d.max.x,
                d.max.y,
                d.max.z,
                f32::from(u8::from(sph.boundary.open_top)),
            ],
            tension: [
                sph.surface_tension.coefficient,
                sph.surface_tension.threshold,
                0.0,
                0.0,
            ],
            scheme: scheme.coefficients(),
            // y: the divergence solve's bound, or IISPH's ω (which has no divergence solve).
            dfsph: implicit.map_or([0.0; 4], |i| {
                let d = i.params;
                [
                    d.max_density_error,
                    i.iisph_omega.unwrap_or(d.max_divergence_error),
                    d.min_iterations as f32,
                    d.max_iterations as f32,
                ]
            }),
            flags: [
                u32::from(dfsph.is_some()),
                u32::from(dfsph.is_some_and(|d| d.warm_start)),
                // Clamp faces as mirrors, as the CPU has them (`solver/mirror.rs`).
                u32::from(
                    sph.boundary.kind == spherode_core::pipeline::BoundaryKind::Clamp
                        && !setup.pressure_solver.implicit(),
                ),
                dfsph.map_or(0, |d| d.min_divergence_iterations),
            ],
            walls: [
                spherode_sph::setup::wall_viscosity(p, h, setup.speed_of_sound),
                setup.walls.weight,
                0.0,
                setup.grains.contact,
            ],
            grains: [
                setup.grain_fill_norm(),
                setup.grains.buoyancy,
                setup.grains.relaxation_time,
                setup.grains.friction,
            ],
            erosion: erosion.as_ref().map_or([0.0; 4], |e| e.erosion),
            transport: erosion.as_ref().map_or([0.0; 4], |e| e.transport),
            erosion_flags: erosion.as_ref().map_or([0; 4], |e| e.flags),
        };

        fits(&ctx.device.limits(), n, cells)?;
        let mut kernels = KernelSources::new(&setup.kernels)?;
        if let Some(e) = &erosion {
            kernels = kernels.with_law(&e.law);
        }
        let needs = (
            scheme == Scheme::VelocityVerlet,
            sph.xsph > 0.0,
            dfsph.is_some(),
            erosion.is_some(),
        );
        let buffers = Buffers::upload(ctx, world, cells, &table, needs)?;
        let passes = Passes::new(
            ctx,
            &kernels,
            &buffers,
            &params,
            scheme,
            implicit,
            erosion.as_ref(),
        )?;
        // A step that erodes cannot be undone (its phase changes are not kept), so with
        // erosion DFSPH encodes every round up to max_iterations and is never run again.
        let max_rounds = dfsph.map_or(0, |d| d.max_iterations);
        let rounds = if erosion.is_some() {
            max_rounds
        } else {
            max_rounds.min(dfsph::MIN_ROUNDS)
        };
        // Every step ends with an evaluation; the first starts from one at the upload.
        passes.prime(ctx)?;
        Ok(WgpuSolver {
            ctx,
            buffers,
            passes,
            params,
            dt,
            n,
            time_step: setup.time_step,
            guard: setup.guard,
            rest_density: rest,
            warned: false,
            implicit_name: implicit.map_or("", |i| i.name()),
            warm_start: implicit.is_some_and(|i| i.params.warm_start),
            kept_dt: 0.0,
            rounds,
            max_rounds,
            divergence_solve: dfsph.is_some_and(|d| d.divergence_solver),
            redone: 0,
            erodes: erosion.is_some(),
        })
    }

    /// The time-step rule this solver follows (the set-up's, as the CPU solver's is).
    pub fn time_step_rule(&self) -> &TimeStepRule {
        &self.time_step
    }

    /// How many DFSPH steps ran out of the iteration rounds they encoded and were run again
    /// with all of them (see the `dfsph` module): a figure for tests and benchmarks.
    pub fn redone_steps(&self) -> u64 {
        self.redone
    }

    /// The adapter the solver runs on.
    pub fn adapter(&self) -> String {
        self.ctx.describe()
    }

    /// The device's cell grid as the last evaluation built it, read back: for the tests
    /// that hold the counting sort to a CPU one.
    pub fn grid(&self) -> Result<GridSnapshot> {
        let b = &self.buffers;
        let bytes = buffers::download(self.ctx, &[&b.cell_start, &b.cell_count, &b.sorted])?;
        let words = |k: usize, len: usize| -> Vec<u32> {
            bytemuck::pod_collect_to_vec::<u8, u32>(&bytes[k])
                .into_iter()
                .take(len)
                .collect()
        };
        let (o, d) = (self.params.origin, self.params.dims);
        let cells = d[3] as usize;
        Ok(GridSnapshot {
            origin: Vec3::new(o[0], o[1], o[2]),
            cell: o[3],
            dims: glam::UVec3::new(d[0], d[1], d[2]),
            cell_start: words(0, cells),
            cell_count: words(1, cells),
            sorted: words(2, self.n),
        })
    }

    /// Handles on the particle buffers, for a renderer on the same device.
    pub fn device_particles(&self) -> DeviceParticles {
        let b = &self.buffers;
        DeviceParticles {
            pos: b.pos.clone(),
            vel: b.vel.clone(),
            phase: b.phase.clone(),
            rho_p: b.rho_p.clone(),
            normal: b.normal.clone(),
            erosion_state: b.erosion.as_ref().map(|e| e.state.clone()),
            count: self.n as u32,
            rest_density: self.rest_density,
        }
    }
}

/// The solver's cell grid, read back ([`WgpuSolver::grid`]).
#[derive(Debug, Clone)]
pub struct GridSnapshot {
    /// The grid's low corner.
    pub origin: Vec3,
    /// Cell edge length.
    pub cell: f32,
    /// Cells along x, y and z (cell id = x + nx (y + ny z)).
    pub dims: glam::UVec3,
    /// Each cell's first slot in `sorted`.
    pub cell_start: Vec<u32>,
    /// Particles in each cell.
    pub cell_count: Vec<u32>,
    /// Particle indices by cell, each cell's in ascending order.
    pub sorted: Vec<u32>,
}

/// Refuses, before anything is allocated, a scene this device cannot hold: the limit that
/// stops it, and how many particles (or grid cells) fit.
fn fits(limits: &wgpu::Limits, n: usize, cells: usize) -> Result<()> {
    // The widest per-particle array is a vec4<f32>; every pass runs 256 threads a group in
    // one dimension.
    let binding = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    let groups = limits.max_compute_workgroups_per_dimension as u64;
    let refuse = |what: String| Err(Error::Invalid(format!("the wgpu backend: {what}")));
    if n as u64 * 16 > binding {
        return refuse(format!(
            "{n} particles need storage buffers of {} bytes, past this device's \
             max_storage_buffer_binding_size / max_buffer_size of {binding} bytes; \
             at most {} particles fit",
            n as u64 * 16,
            binding / 16
        ));
    }
    if (n as u64).div_ceil(256) > groups {
        return refuse(format!(
            "{n} particles need {} workgroups of 256, past this device's \
             max_compute_workgroups_per_dimension of {groups}; at most {} particles fit",
            (n as u64).div_ceil(256),
            groups * 256
        ));
    }
    if cells as u64 * 4 > binding || (cells as u64).div_ceil(256) > groups {
        return refuse(format!(
            "a grid of {cells} cells is past this device's limits \
             (max_storage_buffer_binding_size {binding} bytes, \
             max_compute_workgroups_per_dimension {groups}); make scene.domain smaller"
        ));
    }
    Ok(())
}

/// The GPU loop covers the core of the method; settings it would ignore are refused, each
/// by its pipeline key. Returns the erosion model as the device runs it.
fn unsupported(setup: &SphSetup) -> Result<Option<DeviceErosion>> {
    let erosion = DeviceErosion::resolve(setup)?;
    let mut missing = Vec::new();
    if Scheme::from_name(setup.integrator.name()).is_none() {
        missing.push(
            "sph.integrator (the GPU integrates with \"symplectic_euler\", \"leapfrog\" or \"velocity_verlet\")",
        );
    }
    if !matches!(setup.pressure_solver.name(), "wcsph" | "dfsph" | "iisph") {
        missing.push(
            "sph.pressure_solver (the GPU solves pressure with \"wcsph\", \"dfsph\" or \"iisph\")",
        );
    }
    if setup.search.name() != "sorted_grid" {
        missing.push(
            "sph.neighbor_search (the GPU builds its own counting-sort grid: use \"sorted_grid\")",
        );
    }
    if missing.is_empty() {
        Ok(erosion)
    } else {
        Err(Error::Invalid(format!(
            "the wgpu backend does not support {}; use sph.backend \"cpu\" or change them",
            missing.join(", ")
        )))
    }
}

impl Solver for WgpuSolver {
    fn name(&self) -> &str {
        "wgpu"
    }

    fn step(&mut self, world: &mut World) -> Result<StepStats> {
        // One submission per step: its phases are timed apart by timestamp queries where
        // the device has them; elsewhere the whole step counts as integration.
        let t = Instant::now();
        let dt = self.dt;
        // As on the CPU (`solver/mod.rs`): after the step changed more than 2×, the kept
        // stiffness is no start, and this step's solve starts cold.
        let warm = u32::from(self.warm_start && (0.5..=2.0).contains(&(dt / self.kept_dt)));
        if self.params.flags[1] != warm {
            self.params.flags[1] = warm;
            self.passes.write_params(self.ctx, &self.params);
        }
        self.kept_dt = dt;
        let mut result = self.passes.step(self.ctx, &self.buffers, self.rounds)?;
        if let Some(s) = result.solves {
            if !s.done[0] || (self.divergence_solve && !s.done[1]) {
                // A solve ran out of the rounds encoded: the step again, with all of them.
                self.redone += 1;
                self.passes.undo_dfsph_step(self.ctx, &self.buffers)?;
                result = self.passes.step(self.ctx, &self.buffers, self.max_rounds)?;
            }
        }
        if let Some(s) = result.solves.filter(|_| !self.erodes) {
            // Room for half as many again as this step needed (and two more), so the next
            // rarely runs out; rounds after convergence dispatch no workgroups, but each
            // still costs a dispatch.
            let needed = s.iterations[0].max(s.iterations[1]);
            self.rounds = (needed + 2 + needed / 2)
                .max(dfsph::MIN_ROUNDS)
                .min(self.max_rounds);
        }
        let figures = result.figures;
        let times = result.times.unwrap_or(PhaseTimes {
            integrate: ms(t),
            ..PhaseTimes::default()
        });
        world.step += 1;
        world.time += dt as f64;
        if figures.bad.is_some() {
            // The device saw a particle the guard stops at: bring the world back and let
            // the guard name it, with the step and time, as on the CPU.
            self.sync(world)?;
            return Err(Error::Gpu(format!(
                "step {}: the device flagged particle {:?} but the read-back state passes the guard",
                world.step, figures.bad
            )));
        }
        // The time-step rule, fed this step's fastest speed, sets the next step.
        let next = self
            .time_step
            .next(figures.max_speed, 0.0, world.step, world.time)?;
        if next != self.dt {
            self.dt = next;
            self.params.gravity[3] = next;
            self.passes.write_params(self.ctx, &self.params);
        }
        world.dt = self.dt;
        let solves = result.solves;
        if let Some(s) = solves.filter(|s| s.hit_max.contains(&true) && !self.warned) {
            self.warned = true;
            let which = if s.hit_max[0] { 0 } else { 1 };
            let advice = if self.implicit_name == "iisph" {
                spherode_sph::IISPH_ADVICE
            } else {
                spherode_sph::DFSPH_ADVICE
            };
            eprintln!(
                "warning: {} {} solve hit max_iterations = {} (mean error {:e}) on the GPU; {advice}",
                self.implicit_name,
                ["constant-density", "divergence"][which],
                s.iterations[which],
                s.errors[which],
            );
        }
        Ok(StepStats {
            dt,
            max_speed: figures.max_speed,
            density_error: figures.density_error,
            pressure_iterations: solves.map_or(0, |s| s.iterations[0]),
            divergence_iterations: solves.map_or(0, |s| s.iterations[1]),
            divergence_error: solves.map_or(0.0, |s| s.errors[1]),
            eroded_mass: result.erosion.map_or(0.0, |e| e.eroded_mass as f64),
            deposited_mass: result.erosion.map_or(0.0, |e| e.deposited_mass as f64),
            times,
        })
    }

    fn device_particles(&self) -> Option<std::sync::Arc<dyn std::any::Any + Send + Sync>> {
        Some(std::sync::Arc::new(WgpuSolver::device_particles(self)))
    }

    fn sync(&mut self, world: &mut World) -> Result<()> {
        WgpuSolver::device_particles(self).download_into(self.ctx, &mut world.particles)?;
        self.guard.check(&world.particles, world.step, world.time)
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::fits;

    #[test]
    fn a_scene_past_the_device_limits_is_refused_with_what_fits() {
        // WebGPU's default limits: 128 MiB storage bindings, 65,535 workgroups a dimension.
        let limits = wgpu::Limits::default();
        assert!(fits(&limits, 1_000_000, 1_000_000).is_ok());
        let err = fits(&limits, 10_000_000, 1_000_000)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("max_storage_buffer_binding_size")
                && err.contains("8388608 particles fit"),
            "{err}"
        );
        let roomy = wgpu::Limits {
            max_storage_buffer_binding_size: 1 << 31,
            max_buffer_size: 1 << 31,
            ..wgpu::Limits::default()
        };
        assert!(
            fits(&roomy, 10_000_000, 1_000_000).is_ok(),
            "10M fit a roomy device"
        );
        let err = fits(&roomy, 20_000_000, 1_000_000).unwrap_err().to_string();
        assert!(
            err.contains("max_compute_workgroups_per_dimension") && err.contains("16776960"),
            "{err}"
        );
    }
}
