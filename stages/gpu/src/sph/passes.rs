//! The compute pipelines of one SPH step, their bind groups and dispatches.

use super::buffers::{read_mapped, Buffers, StepFigures};
use super::dfsph::{DfsphPasses, SolveFigures};
use super::erosion::{DeviceErosion, ErosionFigures, ErosionPasses};
use super::params::Params;
use super::shader::KernelSources;
use super::timing::{self, Timing};
use crate::{checked, wait_idle, GpuContext};
use spherode_core::PhaseTimes;
use spherode_core::Result;
use wgpu::util::DeviceExt;

/// One compute dispatch, ready to encode.
pub(super) struct Pass {
    name: &'static str,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    workgroups: u32,
    /// A buffer zeroed right before this pass (one it accumulates into, or state it
    /// starts).
    pub clear: Option<wgpu::Buffer>,
    /// Workgroup counts read from this buffer at this offset instead of `workgroups`, so an
    /// earlier pass can switch it off on the device (DFSPH's iterations after convergence).
    pub indirect: Option<(wgpu::Buffer, u64)>,
}

/// The integrators the GPU runs: the CPU's built-in schemes, each split around the one
/// evaluation per step as on the CPU (the evaluation ends the step, so the next step starts
/// from accelerations at its own positions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// `symplectic_euler`: kick and drift, then evaluate.
    SymplecticEuler,
    /// `leapfrog`: half kick and drift, evaluate, half kick.
    Leapfrog,
    /// `velocity_verlet`: drift and predict, evaluate, correct.
    VelocityVerlet,
}

impl Scheme {
    /// The coefficients `integrate.wgsl` and `integrate_end.wgsl` read (`Params::scheme`):
    /// q, k before the evaluation, c, w after it.
    pub fn coefficients(self) -> [f32; 4] {
        match self {
            Scheme::SymplecticEuler => [1.0, 1.0, 0.0, 0.0],
            Scheme::Leapfrog => [0.5, 0.5, 0.5, 0.0],
            Scheme::VelocityVerlet => [0.5, 1.0, 0.5, 0.5],
        }
    }

    /// The scheme `sph.integrator` names, if the GPU has it.
    pub fn from_name(name: &str) -> Option<Scheme> {
        match name {
            "symplectic_euler" => Some(Scheme::SymplecticEuler),
            "leapfrog" => Some(Scheme::Leapfrog),
            "velocity_verlet" => Some(Scheme::VelocityVerlet),
            _ => None,
        }
    }
}

/// All passes, ready to dispatch.
pub struct Passes {
    count: Pass,
    scan_blocks: Pass,
    scan_sums: Pass,
    add_offsets: Pass,
    scatter: Pass,
    sort_cells: Pass,
    clamp: Pass,
    density: Pass,
    forces: Pass,
    /// The integrator's part before the evaluation, and after it (none for Euler).
    start: Pass,
    end: Option<Pass>,
    /// XSPH: the corrections, and the move by them.
    xsph: Option<(Pass, Pass)>,
    /// The step's figures: per workgroup, then folded.
    reduce: Pass,
    reduce_final: Pass,
    /// DFSPH's passes, when it solves pressure (the forces pass then leaves it out).
    dfsph: Option<DfsphPasses>,
    /// Erosion's passes and the grains' drag, when the pipeline erodes.
    erosion: Option<ErosionPasses>,
    /// Timestamp queries, where the device has them.
    timing: Option<Timing>,
    params: wgpu::Buffer,
}

/// What one step measured on the device.
pub struct StepResult {
    /// The step's figures (fastest speed, density error, the guard's first bad particle).
    pub figures: StepFigures,
    /// DFSPH's iterations and errors, when it solved pressure.
    pub solves: Option<SolveFigures>,
    /// What erosion did, when the pipeline erodes.
    pub erosion: Option<ErosionFigures>,
    /// Phase times from timestamp queries, where the device has them.
    pub times: Option<PhaseTimes>,
}

impl Passes {
    /// Replaces the constants every pass reads (a new dt); queued before the next step.
    pub fn write_params(&self, ctx: &GpuContext, params: &Params) {
        ctx.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(params));
    }

    /// Compiles every pass the pipeline needs and binds it to the buffers.
    pub fn new(
        ctx: &GpuContext,
        k: &KernelSources,
        b: &Buffers,
        params: &Params,
        scheme: Scheme,
        implicit: Option<super::dfsph::Implicit>,
        erosion: Option<&DeviceErosion>,
    ) -> Result<Passes> {
        let n = params.counts[0];
        let cells = params.dims[3];
        let per = |count: u32, size: u32| count.div_ceil(size).max(1);
        let uniform = checked(ctx, "SPH params", |d| {
            d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("sph params"),
                contents: bytemuck::bytes_of(params),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            })
        })?;
        let make = |name: &'static str, buffers: &[&wgpu::Buffer], workgroups: u32| {
            build(ctx, k, name, &uniform, buffers, workgroups)
        };
        let grid = [&b.cell_start, &b.cell_count, &b.sorted];
        let start = make(
            "integrate",
            &[&b.pos, &b.vel, &b.phase, &b.acc, &b.acc0],
            per(n, 256),
        )?;
        let end = match scheme {
            Scheme::SymplecticEuler => None,
            Scheme::Leapfrog | Scheme::VelocityVerlet => Some(make(
                "integrate_end",
                &[&b.vel, &b.phase, &b.acc, &b.acc0],
                per(n, 256),
            )?),
        };
        let xsph = if params.extra[2] > 0.0 {
            Some((
                make(
                    "xsph",
                    &[
                        &b.pos, &b.vel, &b.phase, grid[0], grid[1], grid[2], &b.rho_p, &b.shift,
                    ],
                    per(n, 256),
                )?,
                make("xsph_apply", &[&b.pos, &b.shift], per(n, 256))?,
            ))
        } else {
            None
        };
        let mut count = make(
            "count",
            &[&b.pos, &b.cell_count, &b.cell_of, &b.rank],
            per(n, 256),
        )?;
        count.clear = Some(b.cell_count.clone());
        let dfsph = match (implicit, &b.dfsph) {
            (Some(i), Some(d)) => Some(DfsphPasses::new(ctx, k, &uniform, b, d, i, n)?),
            _ => None,
        };
        let erosion = match (erosion, &b.erosion) {
            (Some(model), Some(e)) => Some(ErosionPasses::new(ctx, k, &uniform, b, e, model, n)?),
            _ => None,
        };
        Ok(Passes {
            count,
            scan_blocks: make(
                "scan_blocks",
                &[&b.cell_count, &b.cell_start, &b.block_sums],
                per(cells, 256),
            )?,
            scan_sums: make("scan_sums", &[&b.block_sums], 1)?,
            add_offsets: make(
                "add_offsets",
                &[&b.cell_start, &b.block_sums],
                per(cells, 256),
            )?,
            scatter: make(
                "scatter",
                &[&b.cell_of, &b.rank, &b.cell_start, &b.scattered],
                per(n, 256),
            )?,
            sort_cells: make(
                "sort_cells",
                &[
                    &b.cell_of,
                    &b.cell_start,
                    &b.cell_count,
                    &b.scattered,
                    &b.sorted,
                ],
                per(n, 256),
            )?,
            clamp: make("clamp", &[&b.pos, &b.vel, &b.phase], per(n, 256))?,
            reduce: make(
                "reduce",
                &[&b.pos, &b.vel, &b.phase, &b.rho_p, &b.partials],
                per(n, 256),
            )?,
            reduce_final: make("reduce_final", &[&b.partials, &b.figures], 1)?,
            timing: Timing::new(ctx)?,
            density: make(
                "density",
                &[
                    &b.pos,
                    &b.phase,
                    &b.cell_start,
                    &b.cell_count,
                    &b.sorted,
                    &b.rho_p,
                    &b.eos_table,
                ],
                per(n, 256),
            )?,
            forces: make(
                "forces",
                &[
                    &b.pos,
                    &b.vel,
                    &b.phase,
                    &b.cell_start,
                    &b.cell_count,
                    &b.sorted,
                    &b.rho_p,
                    &b.acc,
                ],
                per(n, 256),
            )?,
            start,
            end,
            xsph,
            dfsph,
            erosion,
            params: uniform,
        })
    }

    /// The clamp walls and the cell grid (counting sort of particle indices by cell).
    fn grid(&self) -> [&Pass; 7] {
        [
            &self.clamp,
            &self.count,
            &self.scan_blocks,
            &self.scan_sums,
            &self.add_offsets,
            &self.scatter,
            &self.sort_cells,
        ]
    }

    /// What every step ends with and the next starts from: the grid and densities, then
    /// accelerations (WCSPH) or DFSPH's factors.
    fn evaluation(&self) -> Vec<&Pass> {
        let mut passes = self.grid().to_vec();
        passes.push(&self.density);
        match &self.dfsph {
            Some(d) => passes.push(&d.factor),
            None => passes.extend(self.forces()),
        }
        passes
    }

    /// The accelerations: the fluid's, then the grains' where the pipeline erodes.
    fn forces(&self) -> Vec<&Pass> {
        let mut passes = vec![&self.forces];
        passes.extend(self.erosion.as_ref().map(|e| &e.grains));
        passes
    }

    /// The step's erosion, after the integrator (none when the pipeline does not erode).
    fn erosion(&self) -> impl Iterator<Item = &Pass> {
        self.erosion.iter().flat_map(|e| e.step.iter())
    }

    /// The first evaluation, at the uploaded positions, so the first step starts from its
    /// accelerations (or factors) as every later one does.
    pub fn prime(&self, ctx: &GpuContext) -> Result<()> {
        run(ctx, &[], &self.evaluation(), &[], None)
    }

    /// Undoes a DFSPH step that ran out of rounds: its start copied back, and the grid,
    /// densities and factors it started from made again.
    pub fn undo_dfsph_step(&self, ctx: &GpuContext, b: &Buffers) -> Result<()> {
        let Some(d) = &b.dfsph else {
            return Ok(());
        };
        let back: Vec<_> = d.keep(&b.pos, &b.vel).map(|(a, c)| (c, a)).into();
        run(ctx, &back, &self.evaluation(), &[], None)
    }

    /// One whole step in one command encoder and one submission (see [`Passes::wcsph`] and
    /// [`Passes::dfsph`]), ending with the step's figures (fastest speed, density error,
    /// the guard's first bad particle) reduced on the device and copied for reading. The
    /// GPU never idles between phases; the step is waited for once, and its figures (with
    /// DFSPH's iteration counts and, with timestamp queries, its phase times) read then.
    /// `rounds` is how many iterations each DFSPH solve may take in this submission.
    pub fn step(&self, ctx: &GpuContext, b: &Buffers, rounds: u32) -> Result<StepResult> {
        let (mut passes, marks) = match &self.dfsph {
            Some(d) => self.dfsph(d, rounds),
            None => self.wcsph(),
        };
        let keep: Vec<_> = match &b.dfsph {
            Some(d) => d.keep(&b.pos, &b.vel).into(),
            None => Vec::new(),
        };
        // Erosion's passes end the step's own; the reductions follow.
        let reduce_at = passes.len();
        let eroding_at = reduce_at - self.erosion.as_ref().map_or(0, |e| e.step.len());
        passes.extend([&self.reduce, &self.reduce_final]);
        let mut stamps: Vec<Stamps> = vec![(None, None); passes.len()];
        stamps[0].0 = Some(timing::START);
        for (mark, at) in [
            timing::INTEGRATED,
            timing::GRID,
            timing::DENSITY,
            timing::FORCES,
        ]
        .into_iter()
        .zip(marks)
        {
            stamps[at].1 = Some(mark);
        }
        stamps[passes.len() - 1].1 = Some(timing::END);
        // Erosion runs from the end of the pass before it (a mark of its own, or the one that
        // pass already ends with) to the start of the reductions.
        let eroding = self.erosion.as_ref().map(|_| {
            stamps[reduce_at].0 = Some(timing::ERODED);
            *stamps[eroding_at - 1].1.get_or_insert(timing::ERODING)
        });
        let mut copies = vec![(&b.figures, &b.figures_staging)];
        let mut staging = vec![&b.figures_staging];
        if let Some(d) = &b.dfsph {
            copies.push((&d.state, &d.state_staging));
            staging.push(&d.state_staging);
        }
        let erosion_at = staging.len();
        if let Some(e) = &b.erosion {
            copies.push((&e.figures, &e.figures_staging));
            staging.push(&e.figures_staging);
        }
        run(
            ctx,
            &keep,
            &passes,
            &copies,
            self.timing.as_ref().map(|t| (t, stamps.as_slice())),
        )?;
        // One wait for every read.
        let marks_at = staging.len();
        staging.extend(self.timing.as_ref().map(Timing::staging));
        let bytes = read_mapped(ctx, &staging, "SPH step figures")?;
        let figures = StepFigures::from_bytes(&bytes[0])?;
        let solves = match &b.dfsph {
            Some(_) => Some(SolveFigures::from_bytes(&bytes[1])?),
            None => None,
        };
        let erosion = match &b.erosion {
            Some(_) => Some(ErosionFigures::from_bytes(&bytes[erosion_at])?),
            None => None,
        };
        let times = match &self.timing {
            Some(t) => t.phases(&bytes[marks_at], self.dfsph.is_some(), eroding)?,
            None => None,
        };
        Ok(StepResult {
            figures,
            solves,
            erosion,
            times,
        })
    }

    /// A WCSPH step: the XSPH correction (with the last evaluation's grid and densities),
    /// the integrator's first part, the evaluation, the integrator's last part, erosion.
    /// Returns the passes and where the timestamp marks go: the ends of the integrator's
    /// first part, the grid, density and forces.
    fn wcsph(&self) -> (Vec<&Pass>, [usize; 4]) {
        let mut passes: Vec<&Pass> = Vec::with_capacity(20);
        if let Some((shift, apply)) = &self.xsph {
            passes.extend([shift, apply]);
        }
        passes.push(&self.start);
        let integrated = passes.len() - 1;
        let grid = integrated + self.grid().len();
        passes.extend(self.evaluation());
        let forces = passes.len() - 1;
        passes.extend(&self.end);
        passes.extend(self.erosion());
        (passes, [integrated, grid, grid + 1, forces])
    }

    /// A DFSPH step (see the `dfsph` module): the XSPH correction (then the grid, densities
    /// and factors again), non-pressure forces, v*, the constant-density solve, the drift,
    /// the grid, densities and factors, the divergence solve, the output pressure, erosion.
    /// Returns the passes and the timestamp marks: the ends of the forces, the drift, the
    /// grid and the factors.
    fn dfsph<'a>(&'a self, d: &'a DfsphPasses, rounds: u32) -> (Vec<&'a Pass>, [usize; 4]) {
        let mut passes: Vec<&Pass> = Vec::with_capacity(40 + 6 * rounds as usize);
        if let Some((shift, apply)) = &self.xsph {
            passes.extend([shift, apply]);
            passes.extend(self.evaluation());
        }
        passes.extend(self.forces());
        let forces = passes.len() - 1;
        passes.push(&d.predict);
        d.density.push(&mut passes, &d.params, rounds);
        passes.push(&d.drift);
        let drifted = passes.len() - 1;
        passes.extend(self.evaluation());
        let factors = passes.len() - 1;
        if let Some(div) = &d.divergence {
            div.push(&mut passes, &d.params, rounds);
        }
        passes.push(&d.finish);
        passes.extend(self.erosion());
        (passes, [forces, drifted, factors - 2, factors])
    }
}

/// Compiles pass `name` (its source from `k`) and binds `uniform` at 0 and `buffers` from 1.
pub(super) fn build(
    ctx: &GpuContext,
    k: &KernelSources,
    name: &'static str,
    uniform: &wgpu::Buffer,
    buffers: &[&wgpu::Buffer],
    workgroups: u32,
) -> Result<Pass> {
    checked(ctx, &format!("SPH pass '{name}'"), |d| {
        let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(name),
            source: wgpu::ShaderSource::Wgsl(k.pass_source(name).into()),
        });
        let pipeline = d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(name),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        }];
        for (i, buf) in buffers.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: i as u32 + 1,
                resource: buf.as_entire_binding(),
            });
        }
        let bind_group = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(name),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        Pass {
            name,
            pipeline,
            bind_group,
            workgroups,
            clear: None,
            indirect: None,
        }
    })
}

/// The timestamp marks a pass writes at its beginning and its end.
type Stamps = (Option<u32>, Option<u32>);

/// Encodes the `before` copies, then `passes` in order into one encoder, then the `after`
/// copies, submits once, and waits
/// for it (one wait per step, so steps cannot queue up without bound). Consecutive passes
/// share one compute pass (wgpu orders their dispatches by what they read and write); a new
/// one starts where a buffer is zeroed first or a timestamp is written.
fn run(
    ctx: &GpuContext,
    before: &[(&wgpu::Buffer, &wgpu::Buffer)],
    passes: &[&Pass],
    after: &[(&wgpu::Buffer, &wgpu::Buffer)],
    timing: Option<(&Timing, &[Stamps])>,
) -> Result<()> {
    let stamp = |k: usize| -> Stamps {
        timing
            .and_then(|(_, stamps)| stamps.get(k).copied())
            .unwrap_or((None, None))
    };
    // Runs of passes that can share a compute pass.
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for (k, pass) in passes.iter().enumerate() {
        let starts = pass.clear.is_some() || stamp(k).0.is_some();
        let after_end = k > 0 && stamp(k - 1).1.is_some();
        match runs.last_mut() {
            Some(r) if !starts && !after_end => r.end = k + 1,
            _ => runs.push(k..k + 1),
        }
    }
    checked(ctx, "SPH step", |d| {
        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        for (from, to) in before {
            enc.copy_buffer_to_buffer(from, 0, to, 0, from.size());
        }
        for r in runs {
            if let Some(buf) = &passes[r.start].clear {
                enc.clear_buffer(buf, 0, None);
            }
            let timestamp_writes =
                timing.and_then(|(t, _)| t.writes(stamp(r.start).0, stamp(r.end - 1).1));
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(passes[r.start].name),
                timestamp_writes,
            });
            for p in &passes[r] {
                pass.set_pipeline(&p.pipeline);
                pass.set_bind_group(0, &p.bind_group, &[]);
                match &p.indirect {
                    Some((args, offset)) => pass.dispatch_workgroups_indirect(args, *offset),
                    None => pass.dispatch_workgroups(p.workgroups, 1, 1),
                }
            }
        }
        for (from, to) in after {
            enc.copy_buffer_to_buffer(from, 0, to, 0, from.size());
        }
        if let Some((t, _)) = timing {
            t.resolve(&mut enc);
        }
        ctx.queue.submit([enc.finish()]);
    })?;
    wait_idle(ctx)
}
