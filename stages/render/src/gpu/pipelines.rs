//! Shader modules and render pipelines for each GPU style.

use super::globals::{INSTANCE_ATTRIBUTES, INSTANCE_BYTES};
use super::renderer::GpuStyle;

const COMMON: &str = include_str!("../shaders/common.wgsl");
const SPLAT: &str = include_str!("../shaders/splat.wgsl");
const IMPOSTOR: &str = include_str!("../shaders/impostor.wgsl");
const HQ: &str = include_str!("../shaders/hq_splat.wgsl");

/// The final image format; an sRGB target encodes the linear shading result on write.
pub(crate) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// Depth format (32-bit float: splats of one surface lie very close in depth).
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Accumulation format for `hq_splat` (blendable without extra features).
pub(crate) const ACCUM_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;

/// Everything a style needs on the device, created once per renderer.
pub(crate) struct Pipelines {
    pub globals_layout: wgpu::BindGroupLayout,
    /// `splat` / `sphere_impostor`: the one pass. `hq_splat`: the visibility pass.
    pub main: wgpu::RenderPipeline,
    /// `hq_splat` only: accumulation and normalization passes and the textures' layout.
    pub hq: Option<HqPipelines>,
}

pub(crate) struct HqPipelines {
    pub accumulate: wgpu::RenderPipeline,
    pub normalize: wgpu::RenderPipeline,
    pub textures_layout: wgpu::BindGroupLayout,
}

fn instance_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: INSTANCE_BYTES,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &INSTANCE_ATTRIBUTES,
    }
}

fn strip() -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleStrip,
        ..Default::default()
    }
}

fn depth(write: bool, compare: wgpu::CompareFunction) -> Option<wgpu::DepthStencilState> {
    Some(wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(compare),
        stencil: Default::default(),
        bias: Default::default(),
    })
}

impl Pipelines {
    pub(crate) fn new(device: &wgpu::Device, style: GpuStyle) -> Self {
        let body = match style {
            GpuStyle::Splat => SPLAT,
            GpuStyle::SphereImpostor => IMPOSTOR,
            GpuStyle::HqSplat => HQ,
        };
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(style.name()),
            source: wgpu::ShaderSource::Wgsl(format!("{COMMON}\n{body}").into()),
        });
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("splats"),
            bind_group_layouts: &[Some(&globals_layout)],
            immediate_size: 0,
        });
        let buffers = [Some(instance_layout())];
        let vertex = wgpu::VertexState {
            module: &module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &buffers,
        };
        let color_target = [Some(wgpu::ColorTargetState {
            format: COLOR_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let main = match style {
            GpuStyle::Splat | GpuStyle::SphereImpostor => {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(style.name()),
                    layout: Some(&layout),
                    vertex: vertex.clone(),
                    primitive: strip(),
                    depth_stencil: depth(true, wgpu::CompareFunction::Less),
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some("fs_main"),
                        compilation_options: Default::default(),
                        targets: &color_target,
                    }),
                    multiview_mask: None,
                    cache: None,
                })
            }
            GpuStyle::HqSplat => device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("hq_splat visibility"),
                layout: Some(&layout),
                vertex: vertex.clone(),
                primitive: strip(),
                depth_stencil: depth(true, wgpu::CompareFunction::Less),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_visibility"),
                    compilation_options: Default::default(),
                    targets: &[],
                }),
                multiview_mask: None,
                cache: None,
            }),
        };
        let hq = (style == GpuStyle::HqSplat).then(|| {
            let add = wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            };
            let accum_target = Some(wgpu::ColorTargetState {
                format: ACCUM_FORMAT,
                blend: Some(wgpu::BlendState {
                    color: add,
                    alpha: add,
                }),
                write_mask: wgpu::ColorWrites::ALL,
            });
            let accumulate = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("hq_splat accumulate"),
                layout: Some(&layout),
                vertex,
                primitive: strip(),
                depth_stencil: depth(false, wgpu::CompareFunction::LessEqual),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_accumulate"),
                    compilation_options: Default::default(),
                    targets: &[accum_target.clone(), accum_target],
                }),
                multiview_mask: None,
                cache: None,
            });
            let tex = |binding| wgpu::BindGroupLayoutEntry {
                binding,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            };
            let textures_layout =
                device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("hq_splat accumulators"),
                    entries: &[tex(0), tex(1)],
                });
            let full_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("hq_splat normalize"),
                bind_group_layouts: &[Some(&globals_layout), Some(&textures_layout)],
                immediate_size: 0,
            });
            let normalize = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("hq_splat normalize"),
                layout: Some(&full_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_fullscreen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_normalize"),
                    compilation_options: Default::default(),
                    targets: &color_target,
                }),
                multiview_mask: None,
                cache: None,
            });
            HqPipelines {
                accumulate,
                normalize,
                textures_layout,
            }
        });
        Pipelines {
            globals_layout,
            main,
            hq,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every renderer's shader parses and validates with naga, no adapter needed.
    #[test]
    fn every_render_shader_validates() {
        for (name, body) in [
            ("splat", SPLAT),
            ("sphere_impostor", IMPOSTOR),
            ("hq_splat", HQ),
        ] {
            let src = format!("{COMMON}\n{body}");
            let module = naga::front::wgsl::parse_str(&src)
                .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&src)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::all(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
        }
    }
}
