//! The compute pipelines of one SPH step, their bind groups and dispatches.

use super::buffers::{read_mapped, Buffers, StepFigures};
use super::params::Params;
use super::shader::KernelSources;
use super::timing::{self, Timing};
use crate::{checked, wait_idle, GpuContext};
use spherode_core::PhaseTimes;
use spherode_core::Result;
use wgpu::util::DeviceExt;

struct Pass {
    name: &'static str,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    workgroups: u32,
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
    /// Timestamp queries, where the device has them.
    timing: Option<Timing>,
    params: wgpu::Buffer,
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
        Ok(Passes {
            count: make(
                "count",
                &[&b.pos, &b.cell_count, &b.cell_of, &b.rank],
                per(n, 256),
            )?,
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
                &[&b.cell_of, &b.rank, &b.cell_start, &b.sorted],
                per(n, 256),
            )?,
            sort_cells: make(
                "sort_cells",
                &[&b.cell_start, &b.cell_count, &b.sorted],
                per(cells, 256),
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
            params: uniform,
        })
    }

    /// The evaluation that ends every step: the clamp walls, the cell grid (counting sort
    /// of particle indices by cell), density and pressure, accelerations.
    fn evaluation(&self) -> [&Pass; 9] {
        [
            &self.clamp,
            &self.count,
            &self.scan_blocks,
            &self.scan_sums,
            &self.add_offsets,
            &self.scatter,
            &self.sort_cells,
            &self.density,
            &self.forces,
        ]
    }

    /// The first evaluation, at the uploaded positions, so the first step starts from its
    /// accelerations as every later one does.
    pub fn prime(&self, ctx: &GpuContext, b: &Buffers) -> Result<()> {
        run(ctx, Some(&b.cell_count), &self.evaluation(), None, None)
    }

    /// One whole step in one command encoder and one submission: the XSPH correction (with
    /// the last evaluation's grid and densities), the integrator's first part, the
    /// evaluation, the integrator's last part, and the step's figures (fastest speed,
    /// density error, the guard's first bad particle) reduced on the device and copied for
    /// reading. The GPU never idles between phases; the step is waited for once, and its
    /// 16 bytes of figures (and, with timestamp queries, its phase times) read then.
    pub fn step(&self, ctx: &GpuContext, b: &Buffers) -> Result<(StepFigures, Option<PhaseTimes>)> {
        let mut passes: Vec<&Pass> = Vec::with_capacity(16);
        if let Some((shift, apply)) = &self.xsph {
            passes.extend([shift, apply]);
        }
        passes.push(&self.start);
        let integrated = passes.len() - 1;
        passes.extend(self.evaluation());
        let forces = passes.len() - 1;
        passes.extend(&self.end);
        passes.extend([&self.reduce, &self.reduce_final]);
        // Each mark at the end of the last pass of its phase (the grid ends with sort_cells,
        // two passes before forces).
        let mut stamps: Vec<Stamps> = vec![(None, None); passes.len()];
        stamps[0].0 = Some(timing::START);
        stamps[integrated].1 = Some(timing::INTEGRATED);
        stamps[forces - 2].1 = Some(timing::GRID);
        stamps[forces - 1].1 = Some(timing::DENSITY);
        stamps[forces].1 = Some(timing::FORCES);
        stamps[passes.len() - 1].1 = Some(timing::END);
        run(
            ctx,
            Some(&b.cell_count),
            &passes,
            Some((&b.figures, &b.figures_staging)),
            self.timing.as_ref().map(|t| (t, stamps.as_slice())),
        )?;
        // One wait for both reads.
        let mut staging = vec![&b.figures_staging];
        staging.extend(self.timing.as_ref().map(Timing::staging));
        let bytes = read_mapped(ctx, &staging, "SPH step figures")?;
        let figures = StepFigures::from_bytes(&bytes[0])?;
        let times = match (&self.timing, bytes.get(1)) {
            (Some(t), Some(marks)) => t.phases(marks)?,
            _ => None,
        };
        Ok((figures, times))
    }
}

fn build(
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
        }
    })
}

/// The timestamp marks a pass writes at its beginning and its end.
type Stamps = (Option<u32>, Option<u32>);

/// Encodes `passes` in order into one encoder (clearing `cell_count` right before the grid's
/// count pass, which accumulates into it; passes before it still read the last grid),
/// submits once, and waits for it (one wait per step, so steps cannot queue up without
/// bound).
fn run(
    ctx: &GpuContext,
    cell_count: Option<&wgpu::Buffer>,
    passes: &[&Pass],
    copy: Option<(&wgpu::Buffer, &wgpu::Buffer)>,
    timing: Option<(&Timing, &[Stamps])>,
) -> Result<()> {
    let label = passes.iter().map(|p| p.name).collect::<Vec<_>>().join("+");
    checked(ctx, &format!("SPH {label}"), |d| {
        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        for (k, p) in passes.iter().enumerate() {
            if let (Some(buf), "count") = (cell_count, p.name) {
                enc.clear_buffer(buf, 0, None);
            }
            let timestamp_writes = timing.and_then(|(t, stamps)| {
                let (begin, end) = stamps.get(k).copied().unwrap_or((None, None));
                t.writes(begin, end)
            });
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(p.name),
                timestamp_writes,
            });
            pass.set_pipeline(&p.pipeline);
            pass.set_bind_group(0, &p.bind_group, &[]);
            pass.dispatch_workgroups(p.workgroups, 1, 1);
        }
        if let Some((from, to)) = copy {
            enc.copy_buffer_to_buffer(from, 0, to, 0, from.size());
        }
        if let Some((t, _)) = timing {
            t.resolve(&mut enc);
        }
        ctx.queue.submit([enc.finish()]);
    })?;
    wait_idle(ctx)
}
