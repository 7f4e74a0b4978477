//! Marching tetrahedra: each grid cube split into the six tetrahedra around its main
//! diagonal (Kuhn's split, the same in every cube, so neighbouring cubes share their faces'
//! diagonals and the mesh closes), the iso-surface of each tetrahedron as one triangle or
//! two, edge vertices shared between tetrahedra and cubes.

use crate::field::Grid;
use std::collections::HashMap;

/// Cube corner `n` as offsets (x = bit 0, y = bit 1, z = bit 2).
fn corner(n: usize) -> [usize; 3] {
    [n & 1, (n >> 1) & 1, (n >> 2) & 1]
}

/// The six tetrahedra of a cube, around the diagonal from corner 0 to corner 7.
const TETS: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A mesh being built: vertices keyed by the grid edge they lie on.
pub struct Builder<'g> {
    grid: &'g Grid,
    iso: f32,
    edges: HashMap<(usize, usize), u32>,
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise seen from where the field is below the iso value.
    pub triangles: Vec<[u32; 3]>,
}

impl<'g> Builder<'g> {
    /// An empty mesh over `grid` at level `iso`.
    pub fn new(grid: &'g Grid, iso: f32) -> Self {
        Builder {
            grid,
            iso,
            edges: HashMap::new(),
            positions: Vec::new(),
            triangles: Vec::new(),
        }
    }

    /// The vertex on the edge between grid vertices `a` and `b` (positions `pa`, `pb`).
    fn edge_vertex(&mut self, a: (usize, [f32; 3]), b: (usize, [f32; 3])) -> u32 {
        let key = (a.0.min(b.0), a.0.max(b.0));
        if let Some(&v) = self.edges.get(&key) {
            return v;
        }
        let (fa, fb) = (self.grid.values[a.0], self.grid.values[b.0]);
        let t = ((self.iso - fa) / (fb - fa)).clamp(0.0, 1.0);
        let p = [0, 1, 2].map(|d| a.1[d] + t * (b.1[d] - a.1[d]));
        let v = self.positions.len() as u32;
        self.positions.push(p);
        self.edges.insert(key, v);
        v
    }

    /// Adds triangle (a, b, c), turned so its normal points along `out`.
    fn triangle(&mut self, a: u32, b: u32, c: u32, out: [f32; 3]) {
        let p = |v: u32| self.positions[v as usize];
        let n = cross(sub(p(b), p(a)), sub(p(c), p(a)));
        self.triangles.push(if dot(n, out) >= 0.0 {
            [a, b, c]
        } else {
            [a, c, b]
        });
    }

    /// Every cube of the grid.
    pub fn march(&mut self) {
        let g = self.grid;
        let [nx, ny, nz] = g.dims;
        for k in 0..nz.saturating_sub(1) {
            for j in 0..ny.saturating_sub(1) {
                for i in 0..nx.saturating_sub(1) {
                    let at = |n: usize| {
                        let c = corner(n);
                        let (a, b, cc) = (i + c[0], j + c[1], k + c[2]);
                        (g.index(a, b, cc), g.position(a, b, cc))
                    };
                    let cube: [(usize, [f32; 3]); 8] = std::array::from_fn(at);
                    for tet in TETS {
                        self.tetrahedron(tet.map(|n| cube[n]));
                    }
                }
            }
        }
    }

    fn tetrahedron(&mut self, v: [(usize, [f32; 3]); 4]) {
        let inside: Vec<usize> = (0..4)
            .filter(|&n| self.grid.values[v[n].0] > self.iso)
            .collect();
        let outside: Vec<usize> = (0..4).filter(|n| !inside.contains(n)).collect();
        if inside.is_empty() || outside.is_empty() {
            return;
        }
        let mean = |s: &[usize]| {
            let mut m = [0.0f32; 3];
            for &n in s {
                for (md, vd) in m.iter_mut().zip(v[n].1) {
                    *md += vd / s.len() as f32;
                }
            }
            m
        };
        let out = sub(mean(&outside), mean(&inside));
        match (inside.len(), outside.len()) {
            (1, 3) | (3, 1) => {
                let (lone, rest) = if inside.len() == 1 {
                    (inside[0], &outside)
                } else {
                    (outside[0], &inside)
                };
                let e: Vec<u32> = rest
                    .iter()
                    .map(|&n| self.edge_vertex(v[lone], v[n]))
                    .collect();
                self.triangle(e[0], e[1], e[2], out);
            }
            _ => {
                let (a, b, c, d) = (inside[0], inside[1], outside[0], outside[1]);
                let ac = self.edge_vertex(v[a], v[c]);
                let ad = self.edge_vertex(v[a], v[d]);
                let bd = self.edge_vertex(v[b], v[d]);
                let bc = self.edge_vertex(v[b], v[c]);
                self.triangle(ac, ad, bd, out);
                self.triangle(ac, bd, bc, out);
            }
        }
    }
}

/// Unit vertex normals: area-weighted face normals summed per vertex (+z where none).
pub fn vertex_normals(positions: &[[f32; 3]], triangles: &[[u32; 3]], out: &mut Vec<[f32; 3]>) {
    out.clear();
    out.resize(positions.len(), [0.0; 3]);
    for t in triangles {
        let p = t.map(|v| positions[v as usize]);
        let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        for &v in t {
            for (o, nd) in out[v as usize].iter_mut().zip(n) {
                *o += nd;
            }
        }
    }
    for n in out.iter_mut() {
        let l = dot(*n, *n).sqrt();
        *n = if l > 0.0 && l.is_finite() {
            n.map(|x| x / l)
        } else {
            [0.0, 0.0, 1.0]
        };
    }
}
