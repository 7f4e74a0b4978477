//! Welding duplicate positions and finding open edges.
//!
//! OBJ exporters split vertices along UV and normal seams, so a closed surface can look open
//! to index-based topology. Welding positions within a tiny tolerance first makes the
//! closed-ness check (and smooth vertex normals) see the surface as it really is.

use glam::Vec3;
use spherode_core::Mesh;
use std::collections::HashMap;

/// Triangles re-indexed onto merged positions.
#[derive(Debug, Clone)]
pub struct Welded {
    /// For each original vertex, its merged vertex.
    pub remap: Vec<u32>,
    /// Number of merged vertices.
    pub vertex_count: usize,
    /// Triangles over merged vertices.
    pub triangles: Vec<[u32; 3]>,
}

/// Merges positions closer than `tolerance` times the bounding-box diagonal (by snapping to a
/// grid of that size and checking the neighbouring cells).
pub fn weld_positions(mesh: &Mesh, tolerance: f32) -> Welded {
    let bounds = mesh.bounds();
    let cell = (bounds.size().length() * tolerance).max(f32::MIN_POSITIVE);
    let key = |p: Vec3| {
        let q = ((p - bounds.min) / cell).floor();
        (q.x as i64, q.y as i64, q.z as i64)
    };
    let mut buckets: HashMap<(i64, i64, i64), Vec<u32>> = HashMap::new();
    let mut reps: Vec<Vec3> = Vec::new();
    let mut remap = Vec::with_capacity(mesh.positions.len());
    for &p in &mesh.positions {
        let (x, y, z) = key(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = buckets.get(&(x + dx, y + dy, z + dz)) {
                        if let Some(&r) =
                            list.iter().find(|&&r| reps[r as usize].distance(p) <= cell)
                        {
                            found = Some(r);
                            break 'search;
                        }
                    }
                }
            }
        }
        let id = found.unwrap_or_else(|| {
            let id = reps.len() as u32;
            reps.push(p);
            buckets.entry((x, y, z)).or_default().push(id);
            id
        });
        remap.push(id);
    }
    let triangles = mesh
        .triangles
        .iter()
        .map(|t| {
            [
                remap[t[0] as usize],
                remap[t[1] as usize],
                remap[t[2] as usize],
            ]
        })
        .collect();
    Welded {
        remap,
        vertex_count: reps.len(),
        triangles,
    }
}

/// Edges used by an odd number of triangles: the rims of holes. Empty for a closed surface
/// (edges shared by four triangles, as where two closed parts touch, count as closed).
pub fn open_edges(welded: &Welded) -> Vec<[u32; 2]> {
    let mut uses: HashMap<[u32; 2], u32> = HashMap::new();
    for t in &welded.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if a != b {
                *uses.entry([a.min(b), a.max(b)]).or_default() += 1;
            }
        }
    }
    let mut open: Vec<[u32; 2]> = uses
        .into_iter()
        .filter(|(_, n)| n % 2 == 1)
        .map(|(e, _)| e)
        .collect();
    open.sort_unstable();
    open
}

/// Area-weighted vertex normals over welded positions, indexed like `mesh.positions`; what
/// `normals: vertex` uses when the file has no `vn` records.
pub fn smooth_normals(mesh: &Mesh, welded: &Welded) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; welded.vertex_count];
    for (t, wt) in mesh.triangles.iter().zip(&welded.triangles) {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        let n = (b - a).cross(c - a); // length = 2 × area: area weighting for free
        for &v in wt {
            acc[v as usize] += n;
        }
    }
    welded
        .remap
        .iter()
        .map(|&r| acc[r as usize].normalize_or_zero())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_seam_welds_closed() {
        // A tetrahedron whose last face uses copies of the first three vertices.
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let mesh = Mesh {
            positions: vec![p[0], p[1], p[2], p[3], p[0], p[1], p[2]],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [6, 4, 3]],
            ..Mesh::default()
        };
        let w = weld_positions(&mesh, 1e-6);
        assert_eq!(w.vertex_count, 4);
        assert!(open_edges(&w).is_empty());
        let mut open = mesh.clone();
        open.triangles.pop();
        assert_eq!(open_edges(&weld_positions(&open, 1e-6)).len(), 3);
    }
}
