//! Triangle meshes, as loaded from OBJ.

use crate::aabb::Aabb;
use glam::Vec3;
use std::path::PathBuf;

/// An indexed triangle mesh. Degenerate triangles are already removed by the loader.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
    /// Per-vertex normals, when the file has them (same indexing as `positions`).
    pub normals: Option<Vec<Vec3>>,
    /// Per-vertex colours in 0..1, when the file has them.
    pub colors: Option<Vec<[f32; 3]>>,
    /// The file it came from, for error messages.
    pub source: Option<PathBuf>,
    /// Number of zero-area triangles the loader dropped.
    pub skipped_degenerate: usize,
}

impl Mesh {
    /// The corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let [a, b, c] = self.triangles[t];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Area of triangle `t`.
    pub fn area(&self, t: usize) -> f32 {
        let [a, b, c] = self.triangle(t);
        0.5 * (b - a).cross(c - a).length()
    }

    /// Unit face normal of triangle `t` (counter-clockwise winding faces outward).
    pub fn face_normal(&self, t: usize) -> Vec3 {
        let [a, b, c] = self.triangle(t);
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// Total area of all triangles: what a reconstructed surface is measured by, and half of
    /// what a closed mesh's volume estimate needs.
    pub fn surface_area(&self) -> f64 {
        (0..self.triangles.len()).map(|t| self.area(t) as f64).sum()
    }

    /// Signed volume enclosed by the triangles (divergence theorem, in f64): positive when a
    /// closed mesh winds counter-clockwise seen from outside. Meaningful only for closed
    /// meshes; the size warnings of the `volume` sampler and the surface tests use it.
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|&[a, b, c]| {
                let [a, b, c] = [a, b, c].map(|i| self.positions[i as usize].as_dvec3());
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Bounds of all vertices.
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.positions.iter())
    }

    /// A name for messages: the source file or "<mesh>".
    pub fn display_name(&self) -> String {
        self.source
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "<mesh>".into())
    }
}
