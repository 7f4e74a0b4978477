//! Closed meshes built in code, with known area and volume, for tests and benchmarks.

use glam::Vec3;
use spherode_core::Mesh;
use std::f32::consts::PI;

/// An axis-aligned cube of edge `size` centred at the origin, 12 outward-wound triangles.
/// Area 6 size², volume size³.
pub fn cube_mesh(size: f32) -> Mesh {
    let h = 0.5 * size;
    let positions: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 0 { -h } else { h },
                if i & 2 == 0 { -h } else { h },
                if i & 4 == 0 { -h } else { h },
            )
        })
        .collect();
    // Each face as a quad (counter-clockwise seen from outside).
    let quads = [
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
    ];
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    Mesh {
        positions,
        triangles,
        ..Mesh::default()
    }
}

/// A UV sphere of `radius` centred at the origin with `rings` latitude bands and `segments`
/// longitude bands, outward-wound, poles shared (closed).
pub fn sphere_mesh(radius: f32, rings: u32, segments: u32) -> Mesh {
    let mut positions = vec![Vec3::new(0.0, radius, 0.0)];
    for r in 1..rings {
        let theta = PI * r as f32 / rings as f32;
        for s in 0..segments {
            let phi = 2.0 * PI * s as f32 / segments as f32;
            positions.push(
                radius
                    * Vec3::new(
                        theta.sin() * phi.cos(),
                        theta.cos(),
                        theta.sin() * phi.sin(),
                    ),
            );
        }
    }
    positions.push(Vec3::new(0.0, -radius, 0.0));
    let south = positions.len() as u32 - 1;
    let ring = |r: u32, s: u32| 1 + (r - 1) * segments + (s % segments);
    let mut triangles = Vec::new();
    for s in 0..segments {
        triangles.push([0, ring(1, s + 1), ring(1, s)]);
        triangles.push([south, ring(rings - 1, s), ring(rings - 1, s + 1)]);
    }
    for r in 1..rings - 1 {
        for s in 0..segments {
            let (a, b, c, d) = (
                ring(r, s),
                ring(r, s + 1),
                ring(r + 1, s),
                ring(r + 1, s + 1),
            );
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    Mesh {
        positions,
        triangles,
        ..Mesh::default()
    }
}

/// Enclosed volume by the divergence theorem (signed: negative for inside-out meshes).
pub fn mesh_volume(mesh: &Mesh) -> f64 {
    (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t).map(|p| p.as_dvec3());
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

/// Total surface area.
pub fn mesh_area(mesh: &Mesh) -> f64 {
    (0..mesh.triangles.len()).map(|t| mesh.area(t) as f64).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_are_outward_and_measure_right() {
        let c = cube_mesh(2.0);
        assert!((mesh_volume(&c) - 8.0).abs() < 1e-5);
        assert!((mesh_area(&c) - 24.0).abs() < 1e-5);
        for t in 0..c.triangles.len() {
            let [a, b, cc] = c.triangle(t);
            assert!(c.face_normal(t).dot((a + b + cc) / 3.0) > 0.0);
        }
        let s = sphere_mesh(1.0, 32, 64);
        let v = mesh_volume(&s);
        assert!(
            v > 0.0 && (v - 4.0 / 3.0 * std::f64::consts::PI).abs() < 0.05,
            "{v}"
        );
    }
}
