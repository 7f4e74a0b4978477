//! Normals for clouds that have none: PCA over the k nearest neighbours, found with a grid.
//!
//! The normal of a locally flat patch is the direction of least variance of its points, i.e.
//! the eigenvector of the neighbourhood covariance with the smallest eigenvalue (Hoppe et al.
//! 1992). Normals are flipped to point away from the cloud's centroid, which is right for
//! closed, roughly star-shaped objects; renderers shade two-sided, so a wrong sign elsewhere
//! does not show.

use glam::{IVec3, Mat3, Vec3};
use rayon::prelude::*;
use std::collections::HashMap;

/// A uniform grid over points, for k-nearest-neighbour queries.
pub(crate) struct Grid<'a> {
    points: &'a [Vec3],
    origin: Vec3,
    cell: f32,
    cells: HashMap<IVec3, (u32, u32)>,
    order: Vec<u32>,
}

/// Shells of cells searched before falling back to a scan of every point (a shell of radius
/// r has (2r + 1)³ − (2r − 1)³ cells).
const MAX_RING: i32 = 8;

impl<'a> Grid<'a> {
    /// A grid whose cells hold a few points each, assuming the points sample a surface.
    pub(crate) fn new(points: &'a [Vec3]) -> Self {
        let b = spherode_core::Aabb::from_points(points.iter());
        let s = b.size();
        let area = (s.x * s.y + s.y * s.z + s.z * s.x).max(1e-12);
        let n = points.len().max(1) as f32;
        // A surface's spacing, or a curve's when the points lie (nearly) on a line, whose
        // bounding box has no area to speak of.
        let spacing = (area / n).sqrt().max(s.max_element() / n);
        let cell = (2.0 * spacing).max(s.max_element() * 1e-4).max(1e-6);
        let key = |p: Vec3| ((p - b.min) / cell).floor().as_ivec3();
        let mut keyed: Vec<(IVec3, u32)> = points
            .iter()
            .enumerate()
            .map(|(i, p)| (key(*p), i as u32))
            .collect();
        keyed.sort_unstable_by_key(|(k, i)| (k.x, k.y, k.z, *i));
        let mut cells = HashMap::new();
        let mut start = 0;
        for j in 1..=keyed.len() {
            if j == keyed.len() || keyed[j].0 != keyed[start].0 {
                cells.insert(keyed[start].0, (start as u32, j as u32));
                start = j;
            }
        }
        Grid {
            points,
            origin: b.min,
            cell,
            cells,
            order: keyed.into_iter().map(|(_, i)| i).collect(),
        }
    }

    /// The `k` nearest points to point `i` (itself included), nearest first, into `out`.
    pub(crate) fn knn(&self, i: usize, k: usize, out: &mut Vec<(f32, u32)>) {
        out.clear();
        let p = self.points[i];
        let c = ((p - self.origin) / self.cell).floor().as_ivec3();
        let k = k.min(self.points.len());
        for ring in 0i32.. {
            if ring > MAX_RING {
                // Far sparser here than the grid assumed: look at every point instead of
                // ever larger shells of empty cells.
                out.clear();
                for (j, q) in self.points.iter().enumerate() {
                    let d = (*q - p).length_squared();
                    let j = j as u32;
                    if out.len() < k || d < out[k - 1].0 {
                        let at = out.partition_point(|&(od, oj)| (od, oj) < (d, j));
                        out.insert(at, (d, j));
                        out.truncate(k);
                    }
                }
                return;
            }
            for dz in -ring..=ring {
                for dy in -ring..=ring {
                    for dx in -ring..=ring {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                            continue;
                        }
                        let Some(&(s, e)) = self.cells.get(&(c + IVec3::new(dx, dy, dz))) else {
                            continue;
                        };
                        for &j in &self.order[s as usize..e as usize] {
                            let d = (self.points[j as usize] - p).length_squared();
                            if out.len() < k || d < out[k - 1].0 {
                                let at = out.partition_point(|&(od, oj)| (od, oj) < (d, j));
                                out.insert(at, (d, j));
                                out.truncate(k);
                            }
                        }
                    }
                }
            }
            // Everything within `ring` cells' distance has been seen.
            let reach = ring as f32 * self.cell;
            if out.len() == k && out[k - 1].0 <= reach * reach {
                break;
            }
        }
    }
}

/// Unit normals for `points` by PCA over each point's `k` nearest neighbours (k ≥ 3).
pub fn estimate_normals(points: &[Vec3], k: usize) -> Vec<Vec3> {
    if points.is_empty() {
        return Vec::new();
    }
    let grid = Grid::new(points);
    let centroid = points.iter().copied().sum::<Vec3>() / points.len() as f32;
    (0..points.len())
        .into_par_iter()
        .map_init(Vec::new, |nb, i| {
            grid.knn(i, k.max(3), nb);
            let mean = nb.iter().map(|&(_, j)| points[j as usize]).sum::<Vec3>() / nb.len() as f32;
            let mut cov = Mat3::ZERO;
            for &(_, j) in nb.iter() {
                let d = points[j as usize] - mean;
                cov += Mat3::from_cols(d * d.x, d * d.y, d * d.z);
            }
            let n = smallest_eigenvector(cov);
            if n.dot(points[i] - centroid) < 0.0 {
                -n
            } else {
                n
            }
        })
        .collect()
}

/// Eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix (analytic eigenvalues,
/// then the best-conditioned cross product of rows of A − λI).
fn smallest_eigenvector(a: Mat3) -> Vec3 {
    let (a00, a01, a02) = (a.x_axis.x, a.y_axis.x, a.z_axis.x);
    let (a11, a12, a22) = (a.y_axis.y, a.z_axis.y, a.z_axis.z);
    let p1 = a01 * a01 + a02 * a02 + a12 * a12;
    let q = (a00 + a11 + a22) / 3.0;
    let p2 = (a00 - q).powi(2) + (a11 - q).powi(2) + (a22 - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p < 1e-20 {
        return Vec3::Z; // isotropic: any direction
    }
    let b = (a - Mat3::from_diagonal(Vec3::splat(q))) * (1.0 / p);
    let r = (b.determinant() / 2.0).clamp(-1.0, 1.0);
    let phi = r.acos() / 3.0;
    let lambda = q + 2.0 * p * (phi + 2.0 * std::f32::consts::PI / 3.0).cos();
    let m = a - Mat3::from_diagonal(Vec3::splat(lambda));
    let (r0, r1, r2) = (m.row(0), m.row(1), m.row(2));
    let cands = [r0.cross(r1), r0.cross(r2), r1.cross(r2)];
    let best = cands
        .iter()
        .copied()
        .max_by(|x, y| x.length_squared().total_cmp(&y.length_squared()))
        .unwrap_or(Vec3::Z);
    best.normalize_or(Vec3::Z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_normals_are_perpendicular_to_it() {
        let pts: Vec<Vec3> = (0..400)
            .map(|i| {
                Vec3::new(
                    (i % 20) as f32 * 0.1,
                    0.3,
                    (i / 20) as f32 * 0.1 + (i % 3) as f32 * 0.01,
                )
            })
            .collect();
        for n in estimate_normals(&pts, 8) {
            assert!(n.y.abs() > 0.999, "{n}");
        }
    }

    #[test]
    fn sphere_normals_point_outwards() {
        let n = 2000;
        let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
        let pts: Vec<Vec3> = (0..n)
            .map(|i| {
                let y = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
                let r = (1.0 - y * y).sqrt();
                let t = golden * i as f32;
                Vec3::new(r * t.cos(), y, r * t.sin()) * 2.0
            })
            .collect();
        let normals = estimate_normals(&pts, 10);
        for (p, nrm) in pts.iter().zip(&normals) {
            assert!(nrm.dot(p.normalize()) > 0.99, "{p} {nrm}");
        }
    }

    /// 200 points on a line used to take 40 s (shell after shell of empty cells): the grid
    /// now sizes its cells by the line's spacing, so each point's neighbours lie a cell or two
    /// away.
    #[test]
    fn collinear_points_get_normals_across_the_line() {
        let pts: Vec<Vec3> = (0..200)
            .map(|i| Vec3::new(i as f32 * 0.01, 0.0, 0.0))
            .collect();
        let grid = Grid::new(&pts);
        assert!(
            grid.cell >= 0.01,
            "cell {} for a spacing of 0.01",
            grid.cell
        );
        let n = estimate_normals(&pts, 8);
        assert_eq!(n.len(), 200);
        assert!(
            n.iter().all(|v| v.is_finite() && v.x.abs() < 1e-3),
            "normals across the line"
        );
    }

    #[test]
    fn knn_finds_the_true_nearest() {
        let pts: Vec<Vec3> = (0..300)
            .map(|i| Vec3::new((i * 37 % 101) as f32, (i * 17 % 53) as f32, 0.0) * 0.01)
            .collect();
        let grid = Grid::new(&pts);
        let mut out = Vec::new();
        for i in [0, 57, 299] {
            grid.knn(i, 6, &mut out);
            let mut brute: Vec<(f32, u32)> = pts
                .iter()
                .enumerate()
                .map(|(j, q)| ((*q - pts[i]).length_squared(), j as u32))
                .collect();
            brute.sort_by(|a, b| a.partial_cmp(b).unwrap());
            assert_eq!(out, brute[..6].to_vec());
        }
    }
}
