//! The smoothed particle field φ(x) = Σ_j k(|x − x_j| / r), k(q) = (1 − q²)³ for q < 1, sampled
//! on the vertices of a uniform grid around the points.

/// A field sampled on an `nx × ny × nz` vertex grid starting at `origin`, `cell` apart.
#[derive(Debug, Default)]
pub struct Grid {
    /// Position of vertex (0, 0, 0).
    pub origin: [f32; 3],
    /// Vertex spacing.
    pub cell: f32,
    /// Vertices per axis.
    pub dims: [usize; 3],
    /// φ at every vertex, x fastest.
    pub values: Vec<f32>,
}

/// The smoothing kernel's profile.
pub fn kernel(q2: f32) -> f32 {
    if q2 >= 1.0 {
        0.0
    } else {
        let t = 1.0 - q2;
        t * t * t
    }
}

impl Grid {
    /// Vertex index of (i, j, k).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.dims[0] * (j + self.dims[1] * k)
    }

    /// Position of vertex (i, j, k).
    pub fn position(&self, i: usize, j: usize, k: usize) -> [f32; 3] {
        [
            self.origin[0] + i as f32 * self.cell,
            self.origin[1] + j as f32 * self.cell,
            self.origin[2] + k as f32 * self.cell,
        ]
    }

    /// Samples the field of `points` with radius `r` on vertices `cell` apart, covering the
    /// points' bounds grown by `r` plus a cell (so the surface closes inside the grid).
    /// Refuses a grid of more than `max_vertices`.
    pub fn sample(
        &mut self,
        points: &[[f32; 3]],
        r: f32,
        cell: f32,
        max_vertices: usize,
    ) -> Result<(), String> {
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in points {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let pad = r + cell;
        self.origin = lo.map(|x| x - pad);
        self.cell = cell;
        let mut total = 1usize;
        for d in 0..3 {
            self.dims[d] = ((hi[d] - lo[d] + 2.0 * pad) / cell).ceil() as usize + 1;
            total = total.saturating_mul(self.dims[d]);
        }
        if total > max_vertices {
            return Err(format!(
                "the grid would have {total} vertices (more than {max_vertices}); raise cell_factor"
            ));
        }
        self.values.clear();
        self.values.resize(total, 0.0);
        let reach = (r / cell).ceil() as isize;
        let inv_r2 = 1.0 / (r * r);
        for p in points {
            let c = [0, 1, 2].map(|d| ((p[d] - self.origin[d]) / cell).round() as isize);
            for k in (c[2] - reach).max(0)..=(c[2] + reach).min(self.dims[2] as isize - 1) {
                for j in (c[1] - reach).max(0)..=(c[1] + reach).min(self.dims[1] as isize - 1) {
                    for i in (c[0] - reach).max(0)..=(c[0] + reach).min(self.dims[0] as isize - 1) {
                        let (i, j, k) = (i as usize, j as usize, k as usize);
                        let x = self.position(i, j, k);
                        let q2 =
                            ((x[0] - p[0]).powi(2) + (x[1] - p[1]).powi(2) + (x[2] - p[2]).powi(2))
                                * inv_r2;
                        let at = self.index(i, j, k);
                        self.values[at] += kernel(q2);
                    }
                }
            }
        }
        Ok(())
    }
}
