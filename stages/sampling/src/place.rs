//! Turning a pipeline's `SolidSpec` into world-space solid particles.

use crate::mesh_load::load_mesh;
use crate::samplers::PoissonDiskSampler;
use crate::shapes::mesh_area;
use crate::volume::{fill_volume, VolumeParams};
use glam::{Mat3, Vec3};
use spherode_core::pipeline::SolidSpec;
use spherode_core::{Error, Mesh, NormalSource, PointCloud, Result, SampleRequest, Sampler};

/// Loads `spec.mesh`, centres its bounding box at the origin, scales it by `spec.scale`,
/// rotates it by `spec.rotation` (degrees, about x, then y, then z), moves it to
/// `spec.translation` and fills it with a regular lattice at `spacing`. With
/// `spec.surface_layer`, blue-noise surface points at about the same spacing are added and
/// lattice points closer than half a spacing to the surface are dropped to make room. The
/// SPH and erosion stages build their solids with this.
pub fn place_solid(spec: &SolidSpec, spacing: f32, seed: u64) -> Result<PointCloud> {
    let mesh = load_mesh(&spec.mesh)?;
    let placed = transform_mesh(&mesh, spec)?;
    let fill = fill_volume(&placed, spacing, seed, &VolumeParams::default())?;
    if !spec.surface_layer {
        return Ok(fill.cloud);
    }
    let count = (mesh_area(&placed) / (spacing as f64 * spacing as f64))
        .round()
        .max(1.0) as usize;
    let request = SampleRequest {
        count,
        spacing: None,
        seed,
        normals: NormalSource::Vertex,
    };
    let surface = PoissonDiskSampler::default()
        .sample(&placed, &request)?
        .cloud;
    let mut out = surface;
    let keep: Vec<usize> = (0..fill.depth.len())
        .filter(|&i| fill.depth[i] >= 0.5 * spacing)
        .collect();
    out.positions
        .extend(keep.iter().map(|&i| fill.cloud.positions[i]));
    out.normals
        .extend(keep.iter().map(|&i| fill.cloud.normals[i]));
    if let (Some(c), Some(fc)) = (out.colors.as_mut(), fill.cloud.colors.as_ref()) {
        c.extend(keep.iter().map(|&i| fc[i]));
    }
    Ok(out)
}

/// The mesh as `spec` places it in the world.
pub fn transform_mesh(mesh: &Mesh, spec: &SolidSpec) -> Result<Mesh> {
    if !(spec.scale.is_finite() && spec.scale > 0.0) {
        return Err(Error::Invalid(format!(
            "solid {}: scale must be a positive number, got {}",
            spec.mesh.display(),
            spec.scale
        )));
    }
    let r = spec.rotation * (std::f32::consts::PI / 180.0);
    let rot = Mat3::from_rotation_z(r.z) * Mat3::from_rotation_y(r.y) * Mat3::from_rotation_x(r.x);
    let center = mesh.bounds().center();
    let place = |p: Vec3| rot * ((p - center) * spec.scale) + spec.translation;
    let mut out = mesh.clone();
    out.positions.iter_mut().for_each(|p| *p = place(*p));
    if let Some(n) = out.normals.as_mut() {
        n.iter_mut().for_each(|v| *v = rot * *v);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::cube_mesh;

    #[test]
    fn rotation_is_x_then_y_then_z() {
        let mesh = Mesh {
            positions: vec![Vec3::ZERO, Vec3::Y],
            triangles: vec![],
            ..cube_mesh(1.0)
        };
        let spec = SolidSpec {
            rotation: Vec3::new(90.0, 90.0, 0.0),
            scale: 2.0,
            translation: Vec3::X,
            ..SolidSpec::default()
        };
        let m = transform_mesh(&mesh, &spec).unwrap();
        // Centre (0, 0.5, 0) goes to the origin; +y·scale → (x: +z) → (y: +x).
        assert!(
            (m.positions[1] - (Vec3::X + Vec3::new(1.0, 0.0, 0.0))).length() < 1e-5,
            "{:?}",
            m.positions
        );
    }
}
