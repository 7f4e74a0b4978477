//! The uniform block and the per-splat instance record, laid out as the WGSL expects.

use crate::shading::ViewLights;
use bytemuck::{Pod, Zeroable};
use spherode_core::{Camera, Lighting, SplatCloud};

/// `Globals` in `common.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct Globals {
    view: [[f32; 4]; 4],
    proj: [[f32; 4]; 4],
    key: [f32; 4],
    light: [f32; 4],
    ray: [f32; 4],
    viewport: [f32; 4],
}

impl Globals {
    pub(crate) fn new(camera: &Camera, lighting: &Lighting, depth_offset: f32) -> Self {
        let view = camera.view();
        let l = ViewLights::new(lighting, &view);
        let th = (camera.fov_y_deg.to_radians() * 0.5).tan();
        let aspect = camera.width as f32 / camera.height as f32;
        Globals {
            view: view.to_cols_array_2d(),
            proj: camera.projection().to_cols_array_2d(),
            key: [l.key_dir.x, l.key_dir.y, l.key_dir.z, l.key],
            light: [l.head, l.ambient, l.specular, l.shininess],
            ray: [th * aspect, th, depth_offset, 0.0],
            viewport: [
                camera.width as f32,
                camera.height as f32,
                camera.near,
                camera.far,
            ],
        }
    }
}

/// One splat as the vertex stage reads it (instance step): centre and radius, normal, colour.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct Instance {
    pos_radius: [f32; 4],
    normal: [f32; 4],
    color: [f32; 4],
}

/// Bytes per instance record.
pub(crate) const INSTANCE_BYTES: u64 = std::mem::size_of::<Instance>() as u64;

/// Fills `out` with the records of splats `range` (reusing its allocation).
pub(crate) fn pack(splats: &SplatCloud, range: std::ops::Range<usize>, out: &mut Vec<Instance>) {
    out.clear();
    out.extend(range.map(|i| {
        let p = splats.positions[i];
        let n = splats.normals[i];
        let c = splats.colors[i];
        Instance {
            pos_radius: [p.x, p.y, p.z, splats.radii[i]],
            normal: [n.x, n.y, n.z, 0.0],
            color: [c[0], c[1], c[2], 1.0],
        }
    }));
}

/// The vertex buffer layout matching [`Instance`].
pub(crate) const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4, 2 => Float32x4];
