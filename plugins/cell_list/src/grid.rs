//! The uniform grid behind `cell_list.grid`: cells over the points' bounding box, points
//! sorted by cell with a counting sort.

/// Cells of one build; reused between calls.
#[derive(Debug, Default)]
pub struct Grid {
    origin: [f32; 3],
    inv_cell: f32,
    dims: [usize; 3],
    /// `cell_start[c]..cell_start[c + 1]` indexes `sorted` for cell `c`.
    cell_start: Vec<u32>,
    /// Point indices ordered by cell (ascending within a cell).
    sorted: Vec<u32>,
    cell_of: Vec<u32>,
    /// Next free slot per cell during the counting sort.
    fill: Vec<u32>,
}

/// Upper bound on the number of cells, so sparse clouds in large boxes stay cheap; cells grow
/// beyond the requested size when it is exceeded (still correct, only slower).
const MAX_CELLS: usize = 1 << 22;

impl Grid {
    /// Bins `p` into cells of side at least `cell`.
    pub fn build(&mut self, p: &[[f32; 3]], cell: f32) {
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for q in p {
            for k in 0..3 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        if p.is_empty() {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        let mut cell = cell;
        let dims = loop {
            let d = [0, 1, 2].map(|k| (((hi[k] - lo[k]) / cell) as usize + 1).max(1));
            if d.iter().product::<usize>() <= MAX_CELLS {
                break d;
            }
            cell *= 2.0;
        };
        self.origin = lo;
        self.inv_cell = 1.0 / cell;
        self.dims = dims;
        let n_cells = dims.iter().product::<usize>();
        self.cell_start.clear();
        self.cell_start.resize(n_cells + 1, 0);
        self.cell_of.clear();
        for q in p {
            let c = self.cell_index(self.coords(q));
            self.cell_of.push(c as u32);
            self.cell_start[c + 1] += 1;
        }
        for c in 0..n_cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.clear();
        self.sorted.resize(p.len(), 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.cell_start);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.fill[c as usize];
            self.sorted[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    fn coords(&self, q: &[f32; 3]) -> [usize; 3] {
        [0, 1, 2]
            .map(|k| (((q[k] - self.origin[k]) * self.inv_cell) as usize).min(self.dims[k] - 1))
    }

    fn cell_index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Writes the CSR neighborhoods (self included, ascending) of every point.
    pub fn neighbors(
        &self,
        p: &[[f32; 3]],
        radius: f32,
        offsets: &mut Vec<u32>,
        indices: &mut Vec<u32>,
    ) {
        let r2 = radius * radius;
        offsets.push(0);
        for q in p {
            let start = indices.len();
            let c = self.coords(q);
            for z in c[2].saturating_sub(1)..=(c[2] + 1).min(self.dims[2] - 1) {
                for y in c[1].saturating_sub(1)..=(c[1] + 1).min(self.dims[1] - 1) {
                    for x in c[0].saturating_sub(1)..=(c[0] + 1).min(self.dims[0] - 1) {
                        let cell = self.cell_index([x, y, z]);
                        let (a, b) = (
                            self.cell_start[cell] as usize,
                            self.cell_start[cell + 1] as usize,
                        );
                        for &j in &self.sorted[a..b] {
                            let o = p[j as usize];
                            let d2 = (q[0] - o[0]).powi(2)
                                + (q[1] - o[1]).powi(2)
                                + (q[2] - o[2]).powi(2);
                            if d2 < r2 {
                                indices.push(j);
                            }
                        }
                    }
                }
            }
            indices[start..].sort_unstable();
            offsets.push(indices.len() as u32);
        }
    }
}
