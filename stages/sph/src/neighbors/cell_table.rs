//! One sorted cell table: a set of points sorted by flattened cell index (x fastest) with a
//! radix sort, their positions in that order, and a cell-start table; a lookup walks the
//! (2k+1)³ cells around a point as (2k+1)² contiguous runs.
//!
//! `sorted_grid` keeps two: one for the points that move, rebuilt every search, and one for
//! the static points (walls, uneroded solids), built once and kept while they stay put.

use super::radix::RadixSorter;
use super::CELL_MARGIN;
use glam::{Vec3A, Vec4};
use rayon::prelude::*;

/// Candidates one step of a lookup tests at once (one SSE vector of each coordinate).
const LANES: usize = 4;

/// The grid's geometry for one table.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Grid {
    pub origin: [f64; 3],
    pub inv_cell: f64,
    pub dims: [u32; 3],
}

impl Grid {
    /// A grid of cells at least `radius·factor` wide over the finite `points`, coarsened
    /// until it has at most `limit` cells (correct for any cell ≥ radius).
    pub fn fit(
        points: impl ParallelIterator<Item = Vec3A>,
        radius: f32,
        factor: f32,
        limit: u64,
    ) -> Grid {
        let (lo, hi) = points
            .filter(|p| p.is_finite())
            .fold(
                || (Vec3A::splat(f32::INFINITY), Vec3A::splat(f32::NEG_INFINITY)),
                |(lo, hi), p| (lo.min(p), hi.max(p)),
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
            let v = (x as f64 - o) * self.inv_cell;
            // `as` truncates toward zero and saturates (NaN → 0): the floor for v ≥ 0, and
            // everything below 0 clamps to cell 0 either way (no libm call per coordinate).
            (v as i64).clamp(0, d as i64 - 1) as u32
        };
        [
            c(p.x, self.origin[0], self.dims[0]),
            c(p.y, self.origin[1], self.dims[1]),
            c(p.z, self.origin[2], self.dims[2]),
        ]
    }

    /// Flattened index of cell coordinates.
    #[inline]
    pub fn key(&self, [x, y, z]: [u32; 3]) -> u32 {
        x + self.dims[0] * (y + self.dims[1] * z)
    }

    /// Total cells.
    pub fn cells(&self) -> u32 {
        self.dims[0] * self.dims[1] * self.dims[2]
    }
}

/// A set of points sorted into cells, and the buffers that sorting them again reuses.
#[derive(Debug, Default)]
pub(crate) struct CellTable {
    pub grid: Grid,
    /// Cells to search on each side: 1 for cells ≥ radius, ⌈1/factor⌉ for finer ones.
    reach: u32,
    r2: f32,
    /// The radius the table was built for.
    pub radius: f32,
    /// Sorted cell index of each slot.
    keys: Vec<u32>,
    /// The point (index into the caller's positions) in each sorted slot.
    pub order: Vec<u32>,
    /// Positions in sorted order, one array per axis, so a lookup reads memory
    /// sequentially and tests four candidates at once. A slot whose x is NaN is dead: no
    /// distance test passes it.
    xs: Vec<f32>,
    ys: Vec<f32>,
    zs: Vec<f32>,
    /// `starts[c]` = first sorted slot whose cell is ≥ c (length cells + 1).
    starts: Vec<u32>,
    radix: RadixSorter,
}

impl CellTable {
    /// Sorts the points `members` of `positions` (all of them when `None`) into cells at
    /// least `radius·factor` wide, with at most `max(cells_per_point × members, min_cells)`
    /// cells.
    pub fn build(
        &mut self,
        positions: &[Vec3A],
        members: Option<&[u32]>,
        radius: f32,
        factor: f32,
        cells_per_point: u64,
        min_cells: u64,
    ) {
        let m = members.map_or(positions.len(), <[u32]>::len);
        let limit = (cells_per_point * m as u64).max(min_cells);
        self.grid = match members {
            None => Grid::fit(positions.par_iter().copied(), radius, factor, limit),
            Some(list) => Grid::fit(
                list.par_iter().map(|&i| positions[i as usize]),
                radius,
                factor,
                limit,
            ),
        };
        // Cells at least one radius wide need one neighbor cell each way; finer cells more.
        let cell_over_radius = 1.0 / (self.grid.inv_cell * radius as f64);
        self.reach = if cell_over_radius >= 1.0 {
            1
        } else {
            (1.0 / cell_over_radius).ceil() as u32
        };
        self.r2 = radius * radius;
        self.radius = radius;
        self.order.clear();
        match members {
            None => self.order.extend(0..m as u32),
            Some(list) => self.order.extend_from_slice(list),
        }
        let grid = self.grid;
        self.keys.resize(m, 0);
        self.keys
            .par_iter_mut()
            .with_min_len(1024)
            .zip(self.order.par_iter())
            .for_each(|(k, &i)| *k = grid.key(grid.coords(positions[i as usize])));
        if m == 0 {
            self.xs.clear();
            self.ys.clear();
            self.zs.clear();
            self.starts.clear();
            self.starts.resize(grid.cells() as usize + 1, 0);
            return;
        }
        let cells = grid.cells();
        self.radix.sort(&mut self.keys, &mut self.order, cells - 1);
        for axis in [&mut self.xs, &mut self.ys, &mut self.zs] {
            axis.resize(m, 0.0);
        }
        (&mut self.xs, &mut self.ys, &mut self.zs, &self.order)
            .into_par_iter()
            .with_min_len(1024)
            .for_each(|(x, y, z, &o)| {
                let p = positions[o as usize];
                (*x, *y, *z) = (p.x, p.y, p.z);
            });
        // A lookup's last group of a run reads up to LANES − 1 slots past it; NaN passes no
        // distance test.
        for axis in [&mut self.xs, &mut self.ys, &mut self.zs] {
            axis.extend([f32::NAN; LANES - 1]);
        }
        self.build_starts(cells as usize);
    }

    /// Slots in the table (dead ones included).
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// The position in slot `k`, NaN when the slot is dead.
    #[inline]
    pub fn slot_pos(&self, k: usize) -> Vec3A {
        Vec3A::new(self.xs[k], self.ys[k], self.zs[k])
    }

    /// Whether slot `k` is dead.
    #[inline]
    pub fn is_dead(&self, k: usize) -> bool {
        self.xs[k].is_nan()
    }

    /// Kills slot `k`: no lookup finds its point again.
    pub fn kill(&mut self, k: usize) {
        (self.xs[k], self.ys[k], self.zs[k]) = (f32::NAN, f32::NAN, f32::NAN);
    }

    /// Calls `run(s, e)` for each of the (2k+1)² runs of slots `s..e` whose cells lie
    /// around `p`'s (k the reach), in increasing cell order.
    #[inline]
    fn for_each_run(&self, p: Vec3A, mut run: impl FnMut(usize, usize)) {
        if self.order.is_empty() {
            return;
        }
        let [dx, dy, dz] = self.grid.dims;
        let [x, y, z] = self.grid.coords(p);
        let k = self.reach;
        let x0 = x.saturating_sub(k);
        let x1 = (x + k).min(dx - 1);
        for zz in z.saturating_sub(k)..=(z + k).min(dz - 1) {
            for yy in y.saturating_sub(k)..=(y + k).min(dy - 1) {
                let row = dx * (yy + dy * zz);
                let s = self.starts[(row + x0) as usize] as usize;
                let e = self.starts[(row + x1 + 1) as usize] as usize;
                run(s, e);
            }
        }
    }

    /// Appends every live point of the table within the radius of `p` to `list`, in slot
    /// order. The candidates of a run are tested [`LANES`] at a time, one vector per
    /// coordinate (the last group reads into the arrays' NaN padding and masks the lanes
    /// past the run off), and every candidate is written where the next hit goes, the list
    /// advancing by the compare's bit: no branch on a hit. In a settled or splashing flow a
    /// hit is a coin toss per candidate, and the branch that visited only the hits
    /// mispredicted often enough to triple a lookup (the splash scene at 0.4 s: 13.6 → 8.2 ms
    /// for the fluid's 30k lookups; on its initial lattice, whose hits repeat cell after
    /// cell, the two cost the same). The test is [`super::within`]'s, term for term and lane by
    /// lane, so every search agrees bit for bit.
    #[inline]
    pub fn scan_into(&self, p: Vec3A, list: &mut Vec<u32>) {
        let r2 = self.r2;
        let (qx, qy, qz, radius2) = (
            Vec4::splat(p.x),
            Vec4::splat(p.y),
            Vec4::splat(p.z),
            Vec4::splat(r2),
        );
        self.for_each_run(p, |s, e| {
            let count = e - s;
            list.reserve(count + LANES);
            let mut len = list.len();
            let out = list.as_mut_ptr();
            assert!(e + LANES - 1 <= self.xs.len());
            let at = |v: &Vec<f32>| v[s..].as_ptr();
            let (xs, ys, zs, order) = (
                at(&self.xs),
                at(&self.ys),
                at(&self.zs),
                self.order[s..e].as_ptr(),
            );
            // The hit mask of the group of LANES candidates from `base`.
            let test = |base: usize| {
                // SAFETY: base < count, and the three arrays hold LANES − 1 slots of padding
                // past the last run (asserted above), so the group is in bounds.
                let load = |a: *const f32| {
                    Vec4::from_array(unsafe { a.add(base).cast::<[f32; 4]>().read_unaligned() })
                };
                let dx = qx - load(xs);
                let dy = qy - load(ys);
                let dz = qz - load(zs);
                ((dx * dx + dy * dy) + dz * dz).cmplt(radius2).bitmask()
            };
            let full = count / LANES * LANES;
            for base in (0..full).step_by(LANES) {
                let mask = test(base);
                for lane in 0..LANES {
                    // SAFETY: base + lane < full ≤ count is a slot of the run; `len` grew by
                    // at most the hits so far (≤ count), and `reserve` made room for
                    // count + LANES more. A miss is written over by the next candidate or
                    // lies past the list's end.
                    unsafe { out.add(len).write(*order.add(base + lane)) };
                    len += ((mask >> lane) & 1) as usize;
                }
            }
            // The last, partial group: the lanes past the run are masked off (they read the
            // next cells' slots, or the padding).
            if full < count {
                let valid = count - full;
                let mask = test(full) & (0xf >> (LANES - valid));
                for lane in 0..valid {
                    // SAFETY: as above, full + lane < count.
                    unsafe { out.add(len).write(*order.add(full + lane)) };
                    len += ((mask >> lane) & 1) as usize;
                }
            }
            // SAFETY: slots below `len` were all written above (or were there before).
            unsafe { list.set_len(len) };
        });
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
        let st = super::csr::SyncPtr(self.starts.as_mut_ptr());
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
