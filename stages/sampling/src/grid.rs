//! A uniform grid over points for fixed-radius neighbour queries.
//!
//! Sample elimination and minimum-distance measurement ask "which points lie within r of
//! this one" hundreds of thousands of times; a counting-sorted dense grid answers that by
//! scanning 27 cells, with no tree and no per-query allocation.

use glam::Vec3;
use spherode_core::Aabb;

/// Points bucketed into cubic cells of at least the query radius.
#[derive(Debug, Clone)]
pub struct PointGrid {
    origin: Vec3,
    inv_cell: f32,
    dims: [usize; 3],
    cell_start: Vec<u32>,
    order: Vec<u32>,
}

/// Upper bound on grid cells, so a thin or sparse point set cannot allocate without limit.
const MAX_CELLS: usize = 1 << 24;

impl PointGrid {
    /// Buckets `points` for queries of radius up to `radius`.
    pub fn new(points: &[Vec3], radius: f32) -> Self {
        let bounds = Aabb::from_points(points.iter());
        let size = if bounds.is_empty() {
            Vec3::ZERO
        } else {
            bounds.size()
        };
        let mut cell = radius.max(size.max_element() * 1e-6).max(f32::MIN_POSITIVE);
        let dims = loop {
            let d = (size / cell).floor().as_uvec3() + 1;
            let total = d.x as usize * d.y as usize * d.z as usize;
            if total <= MAX_CELLS.max(points.len() * 2) {
                break [d.x as usize, d.y as usize, d.z as usize];
            }
            cell *= 1.5; // bigger cells stay correct, only slower
        };
        let origin = if bounds.is_empty() {
            Vec3::ZERO
        } else {
            bounds.min
        };
        let mut grid = PointGrid {
            origin,
            inv_cell: 1.0 / cell,
            dims,
            cell_start: vec![0; dims[0] * dims[1] * dims[2] + 1],
            order: vec![0; points.len()],
        };
        let cells: Vec<usize> = points.iter().map(|&p| grid.cell_of(p)).collect();
        for &c in &cells {
            grid.cell_start[c + 1] += 1;
        }
        for i in 1..grid.cell_start.len() {
            grid.cell_start[i] += grid.cell_start[i - 1];
        }
        let mut fill = grid.cell_start.clone();
        for (i, &c) in cells.iter().enumerate() {
            grid.order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    /// Like [`PointGrid::new`], but also reorders the points by cell, so that spatial
    /// neighbours sit close together in memory. Returns the grid over the reordered points,
    /// the reordered points, and for each new index the original one.
    pub fn new_sorted(points: &[Vec3], radius: f32) -> (Self, Vec<Vec3>, Vec<u32>) {
        let mut grid = PointGrid::new(points, radius);
        let order = std::mem::replace(&mut grid.order, (0..points.len() as u32).collect());
        let sorted = order.iter().map(|&i| points[i as usize]).collect();
        (grid, sorted, order)
    }

    fn coords(&self, p: Vec3) -> [usize; 3] {
        let q = ((p - self.origin) * self.inv_cell).floor();
        [
            (q.x.max(0.0) as usize).min(self.dims[0] - 1),
            (q.y.max(0.0) as usize).min(self.dims[1] - 1),
            (q.z.max(0.0) as usize).min(self.dims[2] - 1),
        ]
    }

    fn cell_of(&self, p: Vec3) -> usize {
        let [x, y, z] = self.coords(p);
        (z * self.dims[1] + y) * self.dims[0] + x
    }

    /// Calls `f(j)` for every point index `j` in the cells within one cell of `p` (a superset
    /// of the points within the grid radius), in a fixed order.
    #[inline]
    pub fn for_each_near(&self, p: Vec3, mut f: impl FnMut(u32)) {
        let [x, y, z] = self.coords(p);
        for cz in z.saturating_sub(1)..=(z + 1).min(self.dims[2] - 1) {
            for cy in y.saturating_sub(1)..=(y + 1).min(self.dims[1] - 1) {
                let row = (cz * self.dims[1] + cy) * self.dims[0];
                let lo = self.cell_start[row + x.saturating_sub(1)] as usize;
                let hi = self.cell_start[row + (x + 1).min(self.dims[0] - 1) + 1] as usize;
                for &j in &self.order[lo..hi] {
                    f(j);
                }
            }
        }
    }
}

/// The smallest distance between two of `points` (None for fewer than two points).
pub fn min_distance(points: &[Vec3], hint_radius: f32) -> Option<f32> {
    use rayon::prelude::*;
    if points.len() < 2 {
        return None;
    }
    let mut radius = hint_radius.max(f32::MIN_POSITIVE);
    loop {
        let grid = PointGrid::new(points, radius);
        let best = (0..points.len())
            .into_par_iter()
            .map(|i| {
                let mut d2 = f32::INFINITY;
                grid.for_each_near(points[i], |j| {
                    if j as usize != i {
                        d2 = d2.min(points[i].distance_squared(points[j as usize]));
                    }
                });
                d2
            })
            .reduce(|| f32::INFINITY, f32::min);
        // Only distances within the radius are certain to have been seen.
        if best <= radius * radius {
            return Some(best.sqrt());
        }
        radius *= 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_all_neighbours_and_the_minimum() {
        let pts: Vec<Vec3> = (0..1000)
            .map(|i| Vec3::new((i % 10) as f32, ((i / 10) % 10) as f32, (i / 100) as f32))
            .collect();
        let grid = PointGrid::new(&pts, 1.0);
        let mut near = 0;
        grid.for_each_near(Vec3::splat(5.0), |j| {
            if pts[j as usize].distance(Vec3::splat(5.0)) <= 1.0 {
                near += 1;
            }
        });
        assert_eq!(near, 7);
        assert_eq!(min_distance(&pts, 0.1), Some(1.0));
    }
}
