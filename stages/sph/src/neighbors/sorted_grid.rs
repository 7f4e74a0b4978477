//! `sorted_grid`: particles sorted by flattened cell index (x fastest) with a radix sort, a
//! cell-start table, and a 27-cell lookup walked as 9 contiguous runs of 3 cells (with
//! `cell_factor` < 1, finer cells and a (2k+1)³ lookup that tests fewer candidates).
//!
//! After Bayraktar, Güdükbay & Özgüç ("GPU-based neighbor-search algorithm for particle
//! simulations") and Green's CUDA particles. The sort order is also a spatial permutation:
//! the solver reorders particles by it so neighbors sit close in memory.

use super::csr::{fill, Blocks, Scan, SyncPtr};
use super::radix::RadixSorter;
use super::{within, GridParams, CELL_MARGIN};
use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::{NeighborSearch, Neighborhoods, Result};

/// The sorted-grid search and its reusable buffers.
#[derive(Debug, Default)]
pub struct SortedGrid {
    params: GridParams,
    /// Flattened cell index of each point, in input order.
    cell_of: Vec<u32>,
    /// Sorted cell indices.
    keys: Vec<u32>,
    /// Input index of each sorted slot: the spatial permutation.
    order: Vec<u32>,
    /// Positions in sorted order, so the inner loop reads memory sequentially.
    sorted_pos: Vec<Vec3A>,
    /// `starts[c]` = first sorted slot whose cell is ≥ c (length cells + 1).
    starts: Vec<u32>,
    radix: RadixSorter,
    blocks: Blocks,
    has_hint: bool,
}

/// The grid's geometry for one search.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    pub origin: [f64; 3],
    pub inv_cell: f64,
    pub dims: [u32; 3],
}

impl Grid {
    /// A grid of cells at least `radius·factor` wide over the finite points, coarsened
    /// until it has at most `limit` cells (correct for any cell ≥ radius).
    pub fn fit(positions: &[Vec3A], radius: f32, factor: f32, limit: u64) -> Grid {
        let (lo, hi) = positions
            .par_iter()
            .with_min_len(4096)
            .filter(|p| p.is_finite())
            .fold(
                || (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY)),
                |(lo, hi), &p| (lo.min(p), hi.max(p)),
            )
            .reduce(
                || (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY)),
                |a, b| (a.0.min(b.0), a.1.max(b.1)),
            );
        let (lo, hi) = if lo.x.is_finite() {
            (lo, hi)
        } else {
            (Vec3A::ZERO, Vec3A::ZERO)
        };
        let mut cell = if radius.is_finite() {
            radius as f64 * factor as f64 * CELL_MARGIN
        } else {
            f64::INFINITY
        };
        let ext = [
            (hi.x - lo.x) as f64,
            (hi.y - lo.y) as f64,
            (hi.z - lo.z) as f64,
        ];
        loop {
            let d = ext.map(|e| {
                if cell.is_finite() {
                    (e / cell).floor() as u64 + 1
                } else {
                    1
                }
            });
            if d[0].saturating_mul(d[1]).saturating_mul(d[2]) <= limit {
                return Grid {
                    origin: [lo.x as f64, lo.y as f64, lo.z as f64],
                    inv_cell: 1.0 / cell,
                    dims: d.map(|x| x as u32),
                };
            }
            cell *= 2.0;
        }
    }

    /// Integer cell coordinates of `p`, clamped into the grid (non-finite points go to 0).
    #[inline]
    pub fn coords(&self, p: Vec3A) -> [u32; 3] {
        let c = |x: f32, o: f64, d: u32| {
            let v = ((x as f64 - o) * self.inv_cell).floor();
            // `as` saturates (NaN → 0), then clamp into range.
            (v as i64).clamp(0, d as i64 - 1) as u32
        };
        [
            c(p.x, self.origin[0], self.dims[0]),
            c(p.y, self.origin[1], self.dims[1]),
            c(p.z, self.origin[2], self.dims[2]),
        ]
    }

    /// Total cells.
    pub fn cells(&self) -> u32 {
        self.dims[0] * self.dims[1] * self.dims[2]
    }
}

struct Lookup<'a> {
    pos: &'a [Vec3A],
    cell_of: &'a [u32],
    sorted_pos: &'a [Vec3A],
    order: &'a [u32],
    starts: &'a [u32],
    dims: [u32; 3],
    /// Cells to search on each side: 1 for cells ≥ radius, ⌈1/factor⌉ for finer ones.
    reach: u32,
    r2: f32,
}

impl Scan for Lookup<'_> {
    #[inline]
    fn scan<F: FnMut(u32)>(&self, i: usize, mut emit: F) {
        let p = self.pos[i];
        let [dx, dy, dz] = self.dims;
        let key = self.cell_of[i];
        let x = key % dx;
        let y = (key / dx) % dy;
        let z = key / (dx * dy);
        let k = self.reach;
        let x0 = x.saturating_sub(k);
        let x1 = (x + k).min(dx - 1);
        for zz in z.saturating_sub(k)..=(z + k).min(dz - 1) {
            for yy in y.saturating_sub(k)..=(y + k).min(dy - 1) {
                let row = dx * (yy + dy * zz);
                let s = self.starts[(row + x0) as usize] as usize;
                let e = self.starts[(row + x1 + 1) as usize] as usize;
                for k in s..e {
                    if within(p, self.sorted_pos[k], self.r2) {
                        emit(self.order[k]);
                    }
                }
            }
        }
    }
}

impl SortedGrid {
    /// A search with these parameters.
    pub fn new(params: GridParams) -> Result<SortedGrid> {
        super::check_factor("sorted_grid", &params, 0.25)?;
        Ok(SortedGrid {
            params,
            ..Default::default()
        })
    }

    /// Like [`NeighborSearch::find`], but leaves the lists of points where `query` is false
    /// empty (the solver skips wall particles this way).
    pub fn find_where(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        query: &(impl Fn(usize) -> bool + Sync),
        out: &mut Neighborhoods,
    ) {
        let n = positions.len();
        assert!(n < u32::MAX as usize / 2, "too many points for u32 indices");
        if n == 0 || radius.is_nan() || radius <= 0.0 {
            out.reset(n);
            self.has_hint = false;
            return;
        }
        let grid = Grid::fit(
            positions,
            radius,
            self.params.cell_factor,
            (4 * n as u64).max(4096),
        );
        // Cells at least one radius wide need one neighbor cell each way; finer cells more.
        let cell_over_radius = 1.0 / (grid.inv_cell * radius as f64);
        let reach = if cell_over_radius >= 1.0 {
            1
        } else {
            (1.0 / cell_over_radius).ceil() as u32
        };
        let [dx, dy, _] = grid.dims;
        self.cell_of.resize(n, 0);
        self.cell_of
            .par_iter_mut()
            .with_min_len(1024)
            .zip(positions.par_iter())
            .for_each(|(c, &p)| {
                let [x, y, z] = grid.coords(p);
                *c = x + dx * (y + dy * z);
            });
        self.keys.clear();
        self.keys.extend_from_slice(&self.cell_of);
        self.order.clear();
        self.order.extend(0..n as u32);
        let cells = grid.cells();
        self.radix.sort(&mut self.keys, &mut self.order, cells - 1);
        self.sorted_pos.resize(n, Vec3A::ZERO);
        self.sorted_pos
            .par_iter_mut()
            .with_min_len(1024)
            .zip(self.order.par_iter())
            .for_each(|(s, &o)| *s = positions[o as usize]);
        self.build_starts(cells as usize);
        let lookup = Lookup {
            pos: positions,
            cell_of: &self.cell_of,
            sorted_pos: &self.sorted_pos,
            order: &self.order,
            starts: &self.starts,
            dims: grid.dims,
            reach,
            r2: radius * radius,
        };
        fill(n, &lookup, query, &mut self.blocks, out);
        self.has_hint = true;
    }

    /// Fills `starts[c]` = first sorted slot with cell ≥ c, for c in 0..=cells.
    fn build_starts(&mut self, cells: usize) {
        let n = self.keys.len();
        self.starts.resize(cells + 1, 0);
        let keys = &self.keys;
        let first = keys[0] as usize;
        let last = keys[n - 1] as usize;
        self.starts[..=first].fill(0);
        self.starts[last + 1..].fill(n as u32);
        let st = SyncPtr(self.starts.as_mut_ptr());
        (1..n).into_par_iter().with_min_len(4096).for_each(|k| {
            let (a, b) = (keys[k - 1] as usize, keys[k] as usize);
            for c in a + 1..=b {
                // SAFETY: keys are sorted, so the ranges (keys[k-1], keys[k]] of different k
                // are disjoint and lie inside 0..=cells.
                unsafe { *st.get().add(c) = k as u32 };
            }
        });
    }
}

impl NeighborSearch for SortedGrid {
    fn name(&self) -> &str {
        "sorted_grid"
    }

    fn find(&mut self, positions: &[Vec3A], radius: f32, out: &mut Neighborhoods) {
        self.find_where(positions, radius, &|_| true, out);
    }

    fn reorder_hint(&self) -> Option<&[u32]> {
        self.has_hint.then_some(&self.order[..])
    }

    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
}
