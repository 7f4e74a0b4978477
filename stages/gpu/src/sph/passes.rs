//! The compute pipelines of one SPH step, their bind groups and dispatches.

use super::buffers::Buffers;
use super::params::Params;
use super::shader::KernelSources;
use crate::{checked, wait_idle, GpuContext};
use spherode_core::Result;
use wgpu::util::DeviceExt;

struct Pass {
    name: &'static str,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    workgroups: u32,
}

/// All passes, ready to dispatch.
pub struct Passes {
    count: Pass,
    scan_blocks: Pass,
    scan_sums: Pass,
    add_offsets: Pass,
    scatter: Pass,
    density: Pass,
    forces: Pass,
    integrate: Pass,
    params: wgpu::Buffer,
}

impl Passes {
    /// Replaces the constants every pass reads (a new dt); queued before the next step.
    pub fn write_params(&self, ctx: &GpuContext, params: &Params) {
        ctx.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(params));
    }

    /// Compiles every pass and binds it to the buffers.
    pub fn new(
        ctx: &GpuContext,
        k: &KernelSources,
        b: &Buffers,
        params: &Params,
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
                per(n, 128),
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
                per(n, 128),
            )?,
            integrate: make(
                "integrate",
                &[&b.pos, &b.vel, &b.phase, &b.acc],
                per(n, 256),
            )?,
            params: uniform,
        })
    }

    /// One whole step in one command encoder and one submission: the cell grid (counting
    /// sort of particle indices by cell), density and pressure, accelerations, integration.
    /// The GPU never idles between phases; the caller waits once, at the step's end.
    pub fn step(&self, ctx: &GpuContext, b: &Buffers) -> Result<()> {
        run(
            ctx,
            Some(&b.cell_count),
            &[
                &self.count,
                &self.scan_blocks,
                &self.scan_sums,
                &self.add_offsets,
                &self.scatter,
                &self.density,
                &self.forces,
                &self.integrate,
            ],
        )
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

/// Encodes `passes` in order (after clearing `clear`) into one encoder, submits once, and
/// waits for it (one wait per step, so steps cannot queue up without bound).
fn run(ctx: &GpuContext, clear: Option<&wgpu::Buffer>, passes: &[&Pass]) -> Result<()> {
    let label = passes.iter().map(|p| p.name).collect::<Vec<_>>().join("+");
    checked(ctx, &format!("SPH {label}"), |d| {
        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        if let Some(buf) = clear {
            enc.clear_buffer(buf, 0, None);
        }
        for p in passes {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(p.name),
                timestamp_writes: None,
            });
            pass.set_pipeline(&p.pipeline);
            pass.set_bind_group(0, &p.bind_group, &[]);
            pass.dispatch_workgroups(p.workgroups, 1, 1);
        }
        ctx.queue.submit([enc.finish()]);
    })?;
    wait_idle(ctx)
}
