//! Example plugin `blobs`: a surface reconstructor, `blobs.tetra`.
//!
//! The particles' smoothed field φ(x) = Σ_j (1 − |x − x_j|²/r²)³ is sampled on a grid of
//! `cell` spacings, and its iso-surface at `level` times the field's value inside a
//! lattice of the scene spacing is extracted by marching tetrahedra ([`tetra`]): a closed
//! mesh with shared vertices, triangles wound counter-clockwise from outside and unit
//! area-weighted vertex normals. Simpler and coarser than the built-in `splashsurf`, and
//! with no dependency but the ABI.

pub mod field;
pub mod tetra;

use serde::Deserialize;
use spherode_plugin_abi::{declare_plugin, PluginSurface, SurfaceMesh};
use std::ffi::CStr;

/// Parameters of `blobs.tetra`, in particle spacings where they are lengths.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Radius r of each particle's contribution (spacings).
    pub radius: f32,
    /// Grid cell (spacings).
    pub cell: f32,
    /// Iso level as a share of the field inside the bulk.
    pub level: f32,
    /// Grid vertices at most (memory guard).
    pub max_vertices: usize,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            radius: 2.0,
            cell: 0.5,
            level: 0.5,
            max_vertices: 20_000_000,
        }
    }
}

/// The reconstructor, with its grid and normal buffers kept between frames.
pub struct Blobs {
    p: Params,
    grid: field::Grid,
}

/// φ inside a cubic lattice of spacing 1 with radius `r` (spacings): the bulk value.
fn bulk_field(r: f32) -> f32 {
    let n = r.ceil() as i32;
    let mut sum = 0.0;
    for k in -n..=n {
        for j in -n..=n {
            for i in -n..=n {
                sum += field::kernel(((i * i + j * j + k * k) as f32) / (r * r));
            }
        }
    }
    sum
}

impl PluginSurface for Blobs {
    const NAME: &'static CStr = c"tetra";
    const SUMMARY: &'static CStr =
        c"marching tetrahedra over a smoothed particle field, closed, with vertex normals (plugin)";

    fn new(params: &str) -> Result<Self, String> {
        let p: Params =
            ron::from_str(params).map_err(|e| format!("blobs.tetra: bad params: {e}"))?;
        if !(p.radius >= 1.0 && p.radius.is_finite()) {
            return Err(format!(
                "blobs.tetra: radius must be at least 1 spacing, got {}",
                p.radius
            ));
        }
        if !(p.cell > 0.05 && p.cell <= p.radius) {
            return Err(format!(
                "blobs.tetra: cell must be in (0.05, radius], got {}",
                p.cell
            ));
        }
        if !(p.level > 0.0 && p.level < 1.0) {
            return Err(format!(
                "blobs.tetra: level must be in (0, 1), got {}",
                p.level
            ));
        }
        Ok(Blobs {
            p,
            grid: field::Grid::default(),
        })
    }

    fn reconstruct(
        &mut self,
        positions: &[[f32; 3]],
        spacing: f32,
        mesh: &mut SurfaceMesh,
    ) -> Result<(), String> {
        if positions.is_empty() {
            return Ok(());
        }
        if !(spacing > 0.0 && spacing.is_finite()) {
            return Err(format!(
                "blobs.tetra: spacing must be positive, got {spacing}"
            ));
        }
        let r = self.p.radius * spacing;
        self.grid
            .sample(positions, r, self.p.cell * spacing, self.p.max_vertices)?;
        let iso = self.p.level * bulk_field(self.p.radius);
        let mut b = tetra::Builder::new(&self.grid, iso);
        b.march();
        mesh.positions = b.positions;
        mesh.triangles = b.triangles;
        tetra::vertex_normals(&mesh.positions, &mesh.triangles, &mut mesh.normals);
        Ok(())
    }
}

declare_plugin! {
    name: "blobs",
    surfaces: [Blobs],
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    #[test]
    fn a_ball_of_particles_gives_a_closed_outward_sphere() {
        let (s, radius) = (0.01f32, 0.1f32);
        let n = (radius / s) as i32;
        let mut pts = Vec::new();
        for k in -n..=n {
            for j in -n..=n {
                for i in -n..=n {
                    let p = [i as f32 * s, j as f32 * s, k as f32 * s];
                    if p.iter().map(|x| x * x).sum::<f32>() <= radius * radius {
                        pts.push(p);
                    }
                }
            }
        }
        let mut b = Blobs::new("()").unwrap();
        let mut m = SurfaceMesh::default();
        b.reconstruct(&pts, s, &mut m).unwrap();
        assert!(m.triangles.len() > 500, "{} triangles", m.triangles.len());
        // Every vertex near the ball's surface, its normal pointing out.
        for (p, nrm) in m.positions.iter().zip(&m.normals) {
            let d = p.iter().map(|x| x * x).sum::<f32>().sqrt();
            assert!((d - radius).abs() < 1.5 * s, "vertex at {d}");
            let outward = (p[0] * nrm[0] + p[1] * nrm[1] + p[2] * nrm[2]) / d;
            assert!(outward > 0.5, "normal {nrm:?} at {p:?}");
        }
        // Closed: every edge is shared by exactly two triangles, once each way.
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in &m.triangles {
            for e in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry(e).or_default() += 1;
                *edges.entry((e.1, e.0)).or_default() -= 1;
            }
        }
        assert!(
            edges.values().all(|&c| c == 0),
            "open or inconsistently wound edges"
        );
    }
}
