//! The wgpu renderer shared by the three GPU styles: targets, uploads in chunks, passes.

use super::device::{storage_capacity, DeviceFill, DeviceLook, DevicePipelines};
use super::globals::{pack, Globals, Instance, INSTANCE_BYTES};
use super::pipelines::{Pipelines, ACCUM_FORMAT, COLOR_FORMAT, DEPTH_FORMAT};
use crate::validate::check_inputs;
use serde::Deserialize;
use spherode_core::{Camera, Error, Image, Lighting, Renderer, Result, SplatCloud};
use spherode_gpu::sph::DeviceParticles;
use spherode_gpu::{checked, read_texture_rgba8, GpuContext};

/// Which fragment program and passes a [`GpuSplatRenderer`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GpuStyle {
    /// Opaque elliptical discs (ray–plane per fragment).
    Splat,
    /// Botsch et al. 2005: visibility, Gaussian accumulation, normalization.
    HqSplat,
    /// Ray-traced spheres per fragment.
    SphereImpostor,
}

impl GpuStyle {
    /// The registered renderer name.
    pub fn name(self) -> &'static str {
        match self {
            GpuStyle::Splat => "splat",
            GpuStyle::HqSplat => "hq_splat",
            GpuStyle::SphereImpostor => "sphere_impostor",
        }
    }
}

/// Parameters of the GPU renderers (`params` in the pipeline's `renderer` spec).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GpuParams {
    /// Most splats uploaded and drawn at once; also capped by the device's buffer limits.
    pub chunk_splats: usize,
    /// `hq_splat`: how far behind the front surface (in splat radii) a splat still blends.
    pub depth_offset: f32,
}

impl Default for GpuParams {
    fn default() -> Self {
        GpuParams {
            chunk_splats: 1 << 20,
            depth_offset: 1.0,
        }
    }
}

struct Targets {
    width: u32,
    height: u32,
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    /// `hq_splat`: the two accumulators and their bind group.
    accum: Option<(wgpu::TextureView, wgpu::TextureView, wgpu::BindGroup)>,
}

/// A wgpu splat renderer; holds its pipelines, targets and instance buffer between frames.
pub struct GpuSplatRenderer {
    style: GpuStyle,
    params: GpuParams,
    ctx: &'static GpuContext,
    pipelines: Pipelines,
    globals: wgpu::Buffer,
    globals_group: wgpu::BindGroup,
    targets: Option<Targets>,
    instances: Option<(wgpu::Buffer, u64)>,
    staging: Vec<Instance>,
    /// The compute passes that fill instances from the solver's buffers (first use).
    device: Option<DevicePipelines>,
}

impl std::fmt::Debug for GpuSplatRenderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuSplatRenderer")
            .field("style", &self.style)
            .field("params", &self.params)
            .field("adapter", &self.ctx.adapter_name)
            .finish()
    }
}

impl GpuSplatRenderer {
    /// Creates the pipelines on the shared device; fails with [`Error::Gpu`] (never panics)
    /// when there is no adapter or a pipeline does not build.
    pub fn new(style: GpuStyle, params: GpuParams) -> Result<Self> {
        if !(params.depth_offset.is_finite() && params.depth_offset >= 0.0) {
            return Err(Error::StageParams {
                kind: "renderer".into(),
                name: style.name().into(),
                message: format!(
                    "depth_offset {} must be finite and ≥ 0",
                    params.depth_offset
                ),
            });
        }
        let ctx = spherode_gpu::context()?;
        let (pipelines, globals) = checked(ctx, style.name(), |d| {
            let globals = d.create_buffer(&wgpu::BufferDescriptor {
                label: Some("globals"),
                size: std::mem::size_of::<Globals>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            (Pipelines::new(d, style), globals)
        })?;
        let globals_group = checked(ctx, style.name(), |d| {
            d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("globals"),
                layout: &pipelines.globals_layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                }],
            })
        })?;
        Ok(GpuSplatRenderer {
            style,
            params,
            ctx,
            pipelines,
            globals,
            globals_group,
            targets: None,
            instances: None,
            staging: Vec::new(),
            device: None,
        })
    }

    /// The adapter this renderer draws on.
    pub fn adapter(&self) -> &GpuContext {
        self.ctx
    }

    /// Splats per upload: the parameter, capped by the device's buffer and binding limits.
    fn chunk_capacity(&self) -> u64 {
        let limits = self.ctx.device.limits();
        let by_device = limits.max_buffer_size / INSTANCE_BYTES;
        (self.params.chunk_splats.max(1) as u64)
            .min(by_device)
            .max(1)
    }

    fn ensure_targets(&mut self, width: u32, height: u32) -> Result<()> {
        if self
            .targets
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height)
        {
            return Ok(());
        }
        let max = self.ctx.device.limits().max_texture_dimension_2d;
        if width > max || height > max {
            return Err(Error::Input(format!(
                "{}: image size {width}x{height} exceeds the device's {max} pixel limit",
                self.style.name()
            )));
        }
        let ctx = self.ctx;
        let hq = self.pipelines.hq.as_ref();
        let targets = checked(ctx, "render targets", |d| {
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let make = |label, format, usage| {
                d.create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
            };
            let attach = wgpu::TextureUsages::RENDER_ATTACHMENT;
            let color = make(
                "color",
                COLOR_FORMAT,
                attach | wgpu::TextureUsages::COPY_SRC,
            );
            let depth = make("depth", DEPTH_FORMAT, attach);
            let accum = hq.map(|hq| {
                let usage = attach | wgpu::TextureUsages::TEXTURE_BINDING;
                let a = make("accum color", ACCUM_FORMAT, usage).create_view(&Default::default());
                let b = make("accum normal", ACCUM_FORMAT, usage).create_view(&Default::default());
                let group = d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("hq_splat accumulators"),
                    layout: &hq.textures_layout,
                    entries: &[
                        wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(&a),
                        },
                        wgpu::BindGroupEntry {
                            binding: 1,
                            resource: wgpu::BindingResource::TextureView(&b),
                        },
                    ],
                });
                (a, b, group)
            });
            Targets {
                width,
                height,
                color_view: color.create_view(&Default::default()),
                depth_view: depth.create_view(&Default::default()),
                color,
                accum,
            }
        })?;
        self.targets = Some(targets);
        Ok(())
    }

    fn ensure_instances(&mut self, count: u64) -> Result<()> {
        if self
            .instances
            .as_ref()
            .is_some_and(|(_, cap)| *cap >= count)
        {
            return Ok(());
        }
        let buffer = checked(self.ctx, "instance buffer", |d| {
            d.create_buffer(&wgpu::BufferDescriptor {
                label: Some("splat instances"),
                size: count * INSTANCE_BYTES,
                usage: wgpu::BufferUsages::VERTEX
                    | wgpu::BufferUsages::COPY_DST
                    | wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            })
        })?;
        self.instances = Some((buffer, count));
        Ok(())
    }

    /// Draws `n` splats in chunks of `chunk`: `fill` writes each chunk's instances into the
    /// instance buffer (from the host, or by a compute pass in the chunk's encoder) before
    /// the passes that draw it.
    fn draw(
        &mut self,
        n: usize,
        chunk: usize,
        camera: &Camera,
        lighting: &Lighting,
        fill: Fill,
    ) -> Result<()> {
        self.ensure_targets(camera.width, camera.height)?;
        self.ensure_instances(chunk as u64)?;
        let globals = Globals::new(camera, lighting, self.params.depth_offset);
        self.ctx
            .queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        let bg = lighting.background;
        let background = wgpu::Color {
            r: bg[0] as f64,
            g: bg[1] as f64,
            b: bg[2] as f64,
            a: 1.0,
        };
        let chunks: Vec<std::ops::Range<usize>> = (0..n)
            .step_by(chunk.max(1))
            .map(|s| s..(s + chunk).min(n))
            .collect();
        let Self {
            style,
            ctx,
            pipelines,
            globals_group,
            targets,
            instances,
            staging,
            ..
        } = self;
        let (ctx, style) = (*ctx, *style);
        let t = targets.as_ref().expect("targets exist");
        let (buffer, _) = instances.as_ref().expect("instance buffer exists");
        let pass = Pass {
            label: style.name(),
            depth: &t.depth_view,
            globals: globals_group,
            instances: buffer,
        };
        let mut fill = fill;
        let mut upload =
            |r: &std::ops::Range<usize>, enc: &mut wgpu::CommandEncoder| match &mut fill {
                Fill::Host(splats) => {
                    pack(splats, r.clone(), staging);
                    ctx.queue
                        .write_buffer(buffer, 0, bytemuck::cast_slice(staging));
                }
                Fill::Device(d) => d.fill(ctx, r.clone(), enc),
            };
        let new_encoder = || ctx.device.create_command_encoder(&Default::default());
        match style {
            GpuStyle::Splat | GpuStyle::SphereImpostor => {
                for (k, r) in chunks.iter().enumerate() {
                    let mut enc = new_encoder();
                    upload(r, &mut enc);
                    let colors = [(&t.color_view, background)];
                    pass.run(
                        &mut enc,
                        &pipelines.main,
                        &colors,
                        k == 0,
                        k == 0,
                        r.len() as u32,
                    );
                    ctx.queue.submit([enc.finish()]);
                }
            }
            GpuStyle::HqSplat => {
                let hq = pipelines.hq.as_ref().expect("hq pipelines exist");
                let zero = wgpu::Color::TRANSPARENT;
                let (acc_a, acc_b, group) = t.accum.as_ref().expect("hq targets exist");
                // Pass 1 over every chunk, then pass 2 over every chunk (re-filling when the
                // cloud does not fit in one chunk), then the full-screen normalization.
                for round in 0..2 {
                    for (k, r) in chunks.iter().enumerate() {
                        let mut enc = new_encoder();
                        if chunks.len() > 1 || round == 0 {
                            upload(r, &mut enc);
                        }
                        let count = r.len() as u32;
                        if round == 0 {
                            pass.run(&mut enc, &pipelines.main, &[], k == 0, false, count);
                        } else {
                            let colors = [(acc_a, zero), (acc_b, zero)];
                            pass.run(&mut enc, &hq.accumulate, &colors, false, k == 0, count);
                        }
                        ctx.queue.submit([enc.finish()]);
                    }
                }
                let mut enc = new_encoder();
                {
                    let mut p = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                        label: Some("hq_splat normalize"),
                        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                            view: &t.color_view,
                            depth_slice: None,
                            resolve_target: None,
                            ops: wgpu::Operations {
                                load: wgpu::LoadOp::Clear(background),
                                store: wgpu::StoreOp::Store,
                            },
                        })],
                        depth_stencil_attachment: None,
                        timestamp_writes: None,
                        occlusion_query_set: None,
                        multiview_mask: None,
                    });
                    p.set_pipeline(&hq.normalize);
                    p.set_bind_group(0, &*globals_group, &[]);
                    p.set_bind_group(1, group, &[]);
                    p.draw(0..3, 0..1);
                }
                ctx.queue.submit([enc.finish()]);
            }
        }
        Ok(())
    }

    /// Renders the wgpu solver's particles from its own buffers (same device): no particle
    /// is copied to the host, only the finished image. For looks [`DeviceLook::new`] accepts;
    /// the image matches [`Renderer::render`] of the same particles except that fluid splats
    /// all face the eye (the device keeps no colour-field normals).
    pub fn render_device(
        &mut self,
        particles: &DeviceParticles,
        look: &DeviceLook,
        camera: &Camera,
        lighting: &Lighting,
    ) -> Result<Image> {
        let name = self.style.name();
        if camera.width == 0 || camera.height == 0 {
            return Err(Error::Input(format!(
                "{name}: image size must be at least 1x1"
            )));
        }
        let ctx = self.ctx;
        let n = particles.count as usize;
        let chunk = self
            .chunk_capacity()
            .min(storage_capacity(ctx))
            .min(n.max(1) as u64) as usize;
        checked(ctx, name, |_| -> Result<()> {
            if self.device.is_none() {
                self.device = Some(DevicePipelines::new(ctx)?);
            }
            self.ensure_instances(chunk as u64)?;
            let pipelines = self.device.take().expect("device pipelines exist");
            let out = (|| {
                let (buffer, _) = self.instances.as_ref().expect("instance buffer exists");
                let fill = DeviceFill::new(ctx, &pipelines, particles, look, buffer)?;
                self.draw(n, chunk, camera, lighting, Fill::Device(Box::new(fill)))
            })();
            self.device = Some(pipelines);
            out
        })??;
        let t = self.targets.as_ref().expect("targets exist after drawing");
        read_texture_rgba8(ctx, &t.color)
    }
}

/// Where a chunk's instances come from.
enum Fill<'a> {
    /// Packed on the host from a splat cloud and uploaded.
    Host(&'a SplatCloud),
    /// Written on the device from the solver's particle buffers.
    Device(Box<DeviceFill<'a>>),
}

/// What every instanced splat pass shares: the depth buffer, uniforms and instances.
struct Pass<'a> {
    label: &'a str,
    depth: &'a wgpu::TextureView,
    globals: &'a wgpu::BindGroup,
    instances: &'a wgpu::Buffer,
}

impl Pass<'_> {
    /// Draws the first `count` uploaded instances with `pipeline` into colour targets
    /// `colors` and the depth buffer; the clear flags start a frame, later chunks load.
    fn run(
        &self,
        enc: &mut wgpu::CommandEncoder,
        pipeline: &wgpu::RenderPipeline,
        colors: &[(&wgpu::TextureView, wgpu::Color)],
        clear_depth: bool,
        clear_colors: bool,
        count: u32,
    ) {
        let attachments: Vec<_> = colors
            .iter()
            .map(|(view, clear)| {
                Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: if clear_colors {
                            wgpu::LoadOp::Clear(*clear)
                        } else {
                            wgpu::LoadOp::Load
                        },
                        store: wgpu::StoreOp::Store,
                    },
                })
            })
            .collect();
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(self.label),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: self.depth,
                depth_ops: Some(wgpu::Operations {
                    load: if clear_depth {
                        wgpu::LoadOp::Clear(1.0)
                    } else {
                        wgpu::LoadOp::Load
                    },
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, self.globals, &[]);
        pass.set_vertex_buffer(0, self.instances.slice(..count as u64 * INSTANCE_BYTES));
        pass.draw(0..4, 0..count);
    }
}

impl Renderer for GpuSplatRenderer {
    fn name(&self) -> &str {
        self.style.name()
    }

    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }

    fn render(
        &mut self,
        splats: &SplatCloud,
        camera: &Camera,
        lighting: &Lighting,
    ) -> Result<Image> {
        check_inputs(self.style.name(), splats, camera)?;
        let ctx = self.ctx;
        let name = self.style.name();
        let n = splats.len();
        let chunk = self.chunk_capacity().min(n as u64) as usize;
        // Validation and out-of-memory errors of every call below land in these scopes.
        checked(ctx, name, |_| {
            self.draw(n, chunk, camera, lighting, Fill::Host(splats))
        })??;
        let t = self.targets.as_ref().expect("targets exist after drawing");
        read_texture_rgba8(ctx, &t.color)
    }
}
