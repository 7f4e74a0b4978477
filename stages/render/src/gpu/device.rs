//! Drawing the wgpu solver's particles where they are: a compute pass writes the splat
//! instances from the solver's buffers (colours, orientations, which are drawn), so no
//! particle is copied to the host (`shaders/device_splats.wgsl`).

use super::globals::INSTANCE_BYTES;
use crate::colormap::viridis_stops;
use bytemuck::{Pod, Zeroable};
use glam::Vec3;
use spherode_core::pipeline::{ColorBy, RenderSettings};
use spherode_core::{Error, Result};
use spherode_gpu::sph::DeviceParticles;
use spherode_gpu::{checked, GpuContext};

const SHADER: &str = include_str!("../shaders/device_splats.wgsl");

/// What the device draws the particles with: the colouring, walls shown or hidden, the
/// splat radius and the eye unoriented splats face. Made by [`DeviceLook::new`] only for the
/// looks the device can reproduce.
#[derive(Debug, Clone, Copy)]
pub struct DeviceLook {
    uniform: LookUniform,
}

/// `Look` in `device_splats.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct LookUniform {
    eye: [f32; 4],
    range: [f32; 4],
    counts: [u32; 4],
    fluid: [f32; 4],
    solid: [f32; 4],
    sediment: [f32; 4],
    boundary: [f32; 4],
    viridis: [[f32; 4]; 11],
}

impl DeviceLook {
    /// The look of `settings` for particles at `spacing` seen from `eye`; `None` when it
    /// needs what only the host has (colour-field normals for `surface_only`, the solid's
    /// depths for `eroded_depth`), so the caller reads the particles back instead.
    pub fn new(settings: &RenderSettings, spacing: f32, eye: Vec3) -> Option<DeviceLook> {
        let field = match settings.color_by {
            ColorBy::Phase => 0.0,
            ColorBy::Speed => 1.0,
            ColorBy::Pressure => 2.0,
            ColorBy::Density => 3.0,
            ColorBy::ErodedDepth => return None,
        };
        if settings.surface_only {
            return None;
        }
        let (range, auto) = match settings.color_range {
            Some([a, b]) => ([a, b], 0.0),
            None => ([0.0, 0.0], 1.0),
        };
        let radius = (spacing * settings.radius_scale).max(f32::MIN_POSITIVE);
        let c = &settings.colors;
        let rgb = |v: [f32; 3]| [v[0], v[1], v[2], 1.0];
        Some(DeviceLook {
            uniform: LookUniform {
                eye: [eye.x, eye.y, eye.z, radius],
                range: [range[0], range[1], field, auto],
                counts: [0, 0, u32::from(settings.show_boundary), 0],
                fluid: rgb(c.fluid),
                solid: rgb(c.solid),
                sediment: rgb(c.sediment),
                boundary: rgb(c.boundary),
                viridis: viridis_stops(),
            },
        })
    }
}

/// The compute pipelines, made once per renderer on first use.
pub(crate) struct DevicePipelines {
    layout: wgpu::BindGroupLayout,
    range: wgpu::ComputePipeline,
    splats: wgpu::ComputePipeline,
    look: wgpu::Buffer,
    bounds: wgpu::Buffer,
}

impl DevicePipelines {
    pub(crate) fn new(ctx: &GpuContext) -> Result<DevicePipelines> {
        checked(ctx, "device splats", |d| {
            let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("device splats"),
                source: wgpu::ShaderSource::Wgsl(SHADER.into()),
            });
            let entry = |binding: u32, ty: wgpu::BufferBindingType| wgpu::BindGroupLayoutEntry {
                binding,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            };
            let read = wgpu::BufferBindingType::Storage { read_only: true };
            let write = wgpu::BufferBindingType::Storage { read_only: false };
            let layout = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("device splats"),
                entries: &[
                    entry(0, wgpu::BufferBindingType::Uniform),
                    entry(1, read),
                    entry(2, read),
                    entry(3, read),
                    entry(4, read),
                    entry(5, read),
                    entry(6, write),
                    entry(7, write),
                ],
            });
            let pipeline_layout = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("device splats"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            let pipeline = |entry: &str| {
                d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: Some(&pipeline_layout),
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                })
            };
            let buffer = |label, size, usage| {
                d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage: usage | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                })
            };
            DevicePipelines {
                range: pipeline("range_main"),
                splats: pipeline("splat_main"),
                layout,
                look: buffer(
                    "device look",
                    std::mem::size_of::<LookUniform>() as u64,
                    wgpu::BufferUsages::UNIFORM,
                ),
                bounds: buffer("colour range", 8, wgpu::BufferUsages::STORAGE),
            }
        })
    }
}

/// Fills instance chunks from the particle buffers: the range pass over every particle
/// first (when the colour range comes from them), then each chunk's splats.
pub(crate) struct DeviceFill<'a> {
    pipelines: &'a DevicePipelines,
    group: wgpu::BindGroup,
    look: LookUniform,
}

impl<'a> DeviceFill<'a> {
    /// Binds `particles` and `instances` and, for a colour range taken from the particles,
    /// submits the range pass.
    pub(crate) fn new(
        ctx: &GpuContext,
        pipelines: &'a DevicePipelines,
        particles: &DeviceParticles,
        look: &DeviceLook,
        instances: &wgpu::Buffer,
    ) -> Result<DeviceFill<'a>> {
        let need = particles.count as u64 * 16;
        if particles.pos.size() < need || particles.vel.size() < need {
            return Err(Error::Gpu(format!(
                "device splats: buffers hold fewer than {} particles",
                particles.count
            )));
        }
        let mut look = look.uniform;
        look.counts[3] = particles.count;
        let group = checked(ctx, "device splats", |d| {
            let entries: Vec<wgpu::BindGroupEntry> = [
                &pipelines.look,
                &particles.pos,
                &particles.vel,
                &particles.phase,
                &particles.rho_p,
                &particles.normal,
                &pipelines.bounds,
                instances,
            ]
            .iter()
            .enumerate()
            .map(|(k, b)| wgpu::BindGroupEntry {
                binding: k as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("device splats"),
                layout: &pipelines.layout,
                entries: &entries,
            })
        })?;
        let fill = DeviceFill {
            pipelines,
            group,
            look,
        };
        if look.range[3] > 0.5 {
            ctx.queue
                .write_buffer(&pipelines.look, 0, bytemuck::bytes_of(&look));
            ctx.queue.write_buffer(
                &pipelines.bounds,
                0,
                bytemuck::cast_slice(&[u32::MAX, 0u32]),
            );
            let mut enc = ctx.device.create_command_encoder(&Default::default());
            fill.dispatch(&mut enc, &pipelines.range, particles.count);
            ctx.queue.submit([enc.finish()]);
        }
        Ok(fill)
    }

    fn dispatch(&self, enc: &mut wgpu::CommandEncoder, pipeline: &wgpu::ComputePipeline, n: u32) {
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("device splats"),
            timestamp_writes: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &self.group, &[]);
        pass.dispatch_workgroups(n.div_ceil(256).max(1), 1, 1);
    }

    /// Writes the instances of particles `range` at the start of the instance buffer, in
    /// `enc` ahead of the passes that draw them.
    pub(crate) fn fill(
        &mut self,
        ctx: &GpuContext,
        range: std::ops::Range<usize>,
        enc: &mut wgpu::CommandEncoder,
    ) {
        self.look.counts[0] = range.start as u32;
        self.look.counts[1] = range.len() as u32;
        ctx.queue
            .write_buffer(&self.pipelines.look, 0, bytemuck::bytes_of(&self.look));
        self.dispatch(enc, &self.pipelines.splats, range.len() as u32);
    }
}

/// Most instances one binding of the instance buffer may hold on this device.
pub(crate) fn storage_capacity(ctx: &GpuContext) -> u64 {
    let limits = ctx.device.limits();
    limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
        / INSTANCE_BYTES
}

#[cfg(test)]
mod tests {
    /// The shader parses and validates with naga, no adapter needed.
    #[test]
    fn the_device_splat_shader_validates() {
        let module = naga::front::wgsl::parse_str(super::SHADER)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(super::SHADER)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{e:?}"));
    }
}
