//! Filling a closed mesh with points on a (jittered) lattice.
//!
//! The inside test is the generalized winding number, evaluated with the BVH's far-field
//! approximation, so duplicated seam vertices, T-junctions and small cracks do not flip
//! points the way a single-ray parity test would. Meshes with real holes are refused: their
//! winding number is fractional over a large part of the lattice.

use crate::bvh::TriangleBvh;
use crate::rng::{chunk_rng, unit_f32};
use crate::weld::{open_edges, weld_positions};
use glam::Vec3;
use rand::RngCore;
use rayon::prelude::*;
use spherode_core::{Error, Mesh, PointCloud, Result};

/// Settings of a volume fill.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VolumeParams {
    /// Random offset of each lattice point, as a fraction of the spacing (0: regular).
    pub jitter: f32,
    /// Far-field threshold β of the fast winding number (larger: more exact, slower).
    pub beta: f32,
    /// Refuse the mesh when more than this fraction of lattice points has a winding number
    /// between 0.25 and 0.75 (what holes produce).
    pub max_ambiguous: f32,
}

impl Default for VolumeParams {
    fn default() -> Self {
        VolumeParams {
            jitter: 0.0,
            beta: 2.0,
            max_ambiguous: 0.01,
        }
    }
}

/// The points of a fill, with each point's distance to the surface (used to leave room for a
/// surface layer).
#[derive(Debug, Clone, Default)]
pub struct VolumeFill {
    /// Interior points, normals pointing to the nearest surface point (outward).
    pub cloud: PointCloud,
    /// Distance from each point to the surface.
    pub depth: Vec<f32>,
    /// Lattice points tested.
    pub tested: usize,
    /// Open (boundary) edges found after welding.
    pub open_edges: usize,
}

/// Lattice points above this count are refused rather than filling memory.
const MAX_LATTICE: usize = 400_000_000;

/// Fills `mesh` at `spacing`. Deterministic for `seed` on any number of threads.
pub fn fill_volume(
    mesh: &Mesh,
    spacing: f32,
    seed: u64,
    params: &VolumeParams,
) -> Result<VolumeFill> {
    let name = mesh.display_name();
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(Error::Input(format!(
            "volume sampling of {name}: spacing must be > 0, got {spacing}"
        )));
    }
    if mesh.triangles.is_empty() {
        return Err(Error::Input(format!(
            "volume sampling of {name}: mesh has no triangles"
        )));
    }
    let open = open_edges(&weld_positions(mesh, 1e-6));
    let tris: Vec<[Vec3; 3]> = (0..mesh.triangles.len())
        .map(|t| mesh.triangle(t))
        .collect();
    let bvh = TriangleBvh::new(&tris);

    let bounds = mesh.bounds();
    let size = bounds.size();
    // The small margin keeps an exact multiple (1.0 / 0.1) from gaining a layer to rounding.
    let dims = (size / spacing - Vec3::splat(1e-4))
        .ceil()
        .max(Vec3::ONE)
        .as_uvec3();
    let (nx, ny, nz) = (dims.x as usize, dims.y as usize, dims.z as usize);
    let total = nx.saturating_mul(ny).saturating_mul(nz);
    if total > MAX_LATTICE {
        return Err(Error::Input(format!(
            "volume sampling of {name}: spacing {spacing} gives {total} lattice points; use a larger spacing"
        )));
    }
    // Centre the lattice in the box so the margin is the same on both sides.
    let start = bounds.center() - 0.5 * spacing * (dims.as_vec3() - Vec3::ONE);
    let jitter = params.jitter.clamp(0.0, 1.0) * spacing;
    let beta = params.beta.max(1.0);

    // One z-slab per task; each slab has its own random stream for the jitter.
    let slabs: Vec<(Vec<Vec3>, Vec<f32>, usize)> = (0..nz)
        .into_par_iter()
        .map(|k| {
            let mut rng = chunk_rng(seed, 0x766f_6c75, k as u64);
            let mut inside = Vec::new();
            let mut sign = Vec::new();
            let mut ambiguous = 0usize;
            for j in 0..ny {
                for i in 0..nx {
                    let mut p = start + spacing * Vec3::new(i as f32, j as f32, k as f32);
                    if jitter > 0.0 {
                        let b = rng.next_u64();
                        let c = rng.next_u32();
                        let r =
                            Vec3::new(unit_f32(b as u32), unit_f32((b >> 32) as u32), unit_f32(c));
                        p += (r - Vec3::splat(0.5)) * jitter;
                    }
                    let w = bvh.winding_number(p, beta);
                    if (0.25..0.75).contains(&w.abs()) {
                        ambiguous += 1;
                    }
                    if w.abs() > 0.5 {
                        inside.push(p);
                        sign.push(w.signum());
                    }
                }
            }
            (inside, sign, ambiguous)
        })
        .collect();
    let ambiguous: usize = slabs.iter().map(|s| s.2).sum();
    let fraction = ambiguous as f32 / total as f32;
    if fraction > params.max_ambiguous {
        let hint = if open.is_empty() {
            "its triangles are not consistently oriented".to_string()
        } else {
            format!(
                "it has {} open edges (holes) after welding seam vertices",
                open.len()
            )
        };
        return Err(Error::Input(format!(
            "volume sampling of {name}: the mesh is not closed ({hint}); {:.1}% of lattice points \
             are neither clearly inside nor outside. Close the mesh or sample its surface instead.",
            100.0 * fraction
        )));
    }
    let positions: Vec<Vec3> = slabs.iter().flat_map(|s| s.0.iter().copied()).collect();
    let signs: Vec<f32> = slabs.iter().flat_map(|s| s.1.iter().copied()).collect();
    if positions.is_empty() {
        return Err(Error::Input(format!(
            "volume sampling of {name}: no lattice point fell inside; spacing {spacing} is too \
             coarse for a mesh of size {:.4} x {:.4} x {:.4}",
            size.x, size.y, size.z
        )));
    }

    // Normals and depth from the nearest surface point.
    let colors_in = mesh.colors.as_ref();
    let per_point: Vec<(Vec3, f32, [u8; 3])> = positions
        .par_iter()
        .zip(signs.par_iter())
        .map(|(&p, &s)| {
            let near = bvh.nearest(p).expect("mesh has triangles");
            let outward = near.point - p;
            let n = if near.distance > 1e-6 * spacing {
                outward / near.distance
            } else {
                mesh.face_normal(near.triangle as usize) * s
            };
            let color = colors_in.map_or([0; 3], |cols| {
                let t = mesh.triangles[near.triangle as usize];
                let c = t
                    .iter()
                    .zip(near.barycentric.to_array())
                    .fold(Vec3::ZERO, |acc, (&v, b)| {
                        acc + Vec3::from(cols[v as usize]) * b
                    });
                let c = c.clamp(Vec3::ZERO, Vec3::ONE) * 255.0;
                [c.x.round() as u8, c.y.round() as u8, c.z.round() as u8]
            });
            (n, near.distance, color)
        })
        .collect();
    let normals = per_point.iter().map(|x| x.0).collect();
    let depth = per_point.iter().map(|x| x.1).collect();
    let colors = colors_in.map(|_| per_point.iter().map(|x| x.2).collect());
    Ok(VolumeFill {
        cloud: PointCloud {
            positions,
            normals,
            colors,
        },
        depth,
        tested: total,
        open_edges: open.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::cube_mesh;

    #[test]
    fn cube_fills_exactly_and_open_cube_is_refused() {
        let fill = fill_volume(&cube_mesh(1.0), 0.1, 1, &VolumeParams::default()).unwrap();
        assert_eq!(fill.cloud.len(), 1000);
        assert!(fill.cloud.has_normals());
        let mut open = cube_mesh(1.0);
        open.triangles.truncate(10);
        let e = fill_volume(&open, 0.1, 1, &VolumeParams::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("not closed") && e.contains("open edges"), "{e}");
    }
}
