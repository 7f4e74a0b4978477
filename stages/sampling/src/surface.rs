//! Uniform points on a triangle surface, generic over how a triangle is chosen.
//!
//! Everything per-triangle that the inner loop needs (a corner, two edges, the face normal,
//! corner normals) is laid out contiguously in one table, so a sample costs one triangle
//! pick, one random word for the barycentrics and a few fused multiply-adds. The loop is
//! monomorphised over the [`TrianglePicker`], so there is no dynamic call per sample.

use crate::rng::{chunk_rng, unit_f32, CHUNK};
use crate::weld::{smooth_normals, weld_positions};
use glam::Vec3;
use rand::RngCore;
use rand_pcg::Pcg64Mcg;
use rayon::prelude::*;
use spherode_core::{Error, Mesh, NormalSource, PointCloud, Result};

/// Chooses a triangle with probability proportional to its area.
pub trait TrianglePicker: Sync {
    /// A triangle index drawn from `rng`.
    fn pick(&self, rng: &mut Pcg64Mcg) -> usize;
}

#[derive(Debug, Clone, Copy)]
struct TriRecord {
    a: Vec3,
    e1: Vec3,
    e2: Vec3,
    normal: Vec3,
}

/// Per-triangle data for sampling one mesh.
#[derive(Debug, Clone)]
pub struct SurfaceTable {
    tris: Vec<TriRecord>,
    corner_normals: Option<Vec<[Vec3; 3]>>,
    corner_colors: Option<Vec<[Vec3; 3]>>,
    /// Area of each triangle.
    pub areas: Vec<f64>,
    /// Sum of the areas.
    pub total_area: f64,
    /// Triangles with zero area here plus those the loader dropped.
    pub skipped: usize,
}

impl SurfaceTable {
    /// Builds the table; `normals` decides whether corner normals are prepared (from the file,
    /// or area-weighted over welded positions when the file has none).
    pub fn new(mesh: &Mesh, normals: NormalSource) -> Result<Self> {
        if mesh.triangles.is_empty() {
            return Err(Error::Input(format!(
                "{}: mesh has no triangles",
                mesh.display_name()
            )));
        }
        let n = mesh.positions.len();
        if let Some(bad) = mesh.triangles.iter().flatten().find(|&&i| i as usize >= n) {
            return Err(Error::Input(format!(
                "{}: triangle index {bad} out of range ({n} vertices)",
                mesh.display_name()
            )));
        }
        let tris: Vec<TriRecord> = (0..mesh.triangles.len())
            .map(|t| {
                let [a, b, c] = mesh.triangle(t);
                TriRecord {
                    a,
                    e1: b - a,
                    e2: c - a,
                    normal: mesh.face_normal(t),
                }
            })
            .collect();
        let areas: Vec<f64> = (0..mesh.triangles.len())
            .map(|t| {
                let [a, b, c] = mesh.triangle(t).map(|p| p.as_dvec3());
                0.5 * (b - a).cross(c - a).length()
            })
            .collect();
        let total_area: f64 = areas.iter().sum();
        if !(total_area > 0.0 && total_area.is_finite()) {
            return Err(Error::Input(format!(
                "{}: surface area is {total_area}; nothing to sample",
                mesh.display_name()
            )));
        }
        let zero = areas.iter().filter(|&&a| a <= 0.0).count();
        let corner_normals = (normals == NormalSource::Vertex).then(|| {
            let vn = match &mesh.normals {
                Some(vn) => vn.clone(),
                None => smooth_normals(mesh, &weld_positions(mesh, 1e-6)),
            };
            mesh.triangles
                .iter()
                .map(|t| t.map(|i| vn[i as usize]))
                .collect()
        });
        let corner_colors = mesh.colors.as_ref().map(|cols| {
            mesh.triangles
                .iter()
                .map(|t| t.map(|i| Vec3::from(cols[i as usize])))
                .collect()
        });
        Ok(SurfaceTable {
            tris,
            corner_normals,
            corner_colors,
            areas,
            total_area,
            skipped: mesh.skipped_degenerate + zero,
        })
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// True when there are no triangles (never, for a table that was built).
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Draws `count` points: positions, normals, colours (when the mesh has them) and the
    /// triangle each point came from. Chunk `k` uses generator (seed, stream, k), so the
    /// result does not depend on the number of threads.
    pub fn sample<P: TrianglePicker>(
        &self,
        picker: &P,
        count: usize,
        seed: u64,
        stream: u64,
    ) -> (PointCloud, Vec<u32>) {
        let mut positions = vec![Vec3::ZERO; count];
        let mut normals = vec![Vec3::ZERO; count];
        let mut tri_ids = vec![0u32; count];
        let mut colors = self.corner_colors.as_ref().map(|_| vec![[0u8; 3]; count]);
        {
            let mut color_chunks: Vec<Option<&mut [[u8; 3]]>> = match colors.as_mut() {
                Some(c) => c.chunks_mut(CHUNK).map(Some).collect(),
                None => (0..count.div_ceil(CHUNK)).map(|_| None).collect(),
            };
            let jobs: Vec<_> = positions
                .chunks_mut(CHUNK)
                .zip(normals.chunks_mut(CHUNK))
                .zip(tri_ids.chunks_mut(CHUNK))
                .zip(color_chunks.drain(..))
                .collect();
            jobs.into_par_iter()
                .enumerate()
                .for_each(|(k, (((pos, nor), ids), col))| {
                    let mut rng = chunk_rng(seed, stream, k as u64);
                    self.fill_chunk(picker, &mut rng, pos, nor, ids, col);
                });
        }
        (
            PointCloud {
                positions,
                normals,
                colors,
            },
            tri_ids,
        )
    }

    fn fill_chunk<P: TrianglePicker>(
        &self,
        picker: &P,
        rng: &mut Pcg64Mcg,
        pos: &mut [Vec3],
        nor: &mut [Vec3],
        ids: &mut [u32],
        mut col: Option<&mut [[u8; 3]]>,
    ) {
        for k in 0..pos.len() {
            let t = picker.pick(rng);
            let bits = rng.next_u64();
            let s = unit_f32(bits as u32).sqrt();
            let r2 = unit_f32((bits >> 32) as u32);
            // P = (1 − √r1) A + √r1 (1 − r2) B + √r1 r2 C, written as A + v (B − A) + w (C − A).
            let (v, w) = (s * (1.0 - r2), s * r2);
            let u = 1.0 - s;
            let rec = &self.tris[t];
            pos[k] = rec.a + rec.e1 * v + rec.e2 * w;
            nor[k] = match &self.corner_normals {
                None => rec.normal,
                Some(cn) => {
                    let [n0, n1, n2] = cn[t];
                    (n0 * u + n1 * v + n2 * w)
                        .try_normalize()
                        .unwrap_or(rec.normal)
                }
            };
            ids[k] = t as u32;
            if let (Some(col), Some(cc)) = (col.as_deref_mut(), &self.corner_colors) {
                let [c0, c1, c2] = cc[t];
                let c = (c0 * u + c1 * v + c2 * w).clamp(Vec3::ZERO, Vec3::ONE) * 255.0;
                col[k] = [c.x.round() as u8, c.y.round() as u8, c.z.round() as u8];
            }
        }
    }
}

/// How many distinct triangles appear in `tri_ids`.
pub fn triangles_used(tri_ids: &[u32], triangles: usize) -> usize {
    let mut seen = vec![0u64; triangles.div_ceil(64)];
    for &t in tri_ids {
        seen[t as usize / 64] |= 1 << (t % 64);
    }
    seen.iter().map(|w| w.count_ones() as usize).sum()
}
