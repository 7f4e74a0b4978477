//! Blue-noise surface samples by sample elimination (Yuksel 2015).
//!
//! Oversample uniformly, give every sample a weight that grows with how crowded its
//! neighbourhood is, and repeatedly remove the heaviest sample (updating its neighbours) until
//! exactly N remain. Unlike dart throwing this always returns the requested count, and the
//! neighbour lists come from one grid pass rather than a tree query per sample.

use crate::grid::PointGrid;
use glam::Vec3;
use rayon::prelude::*;

/// Settings of the elimination, as in Yuksel's paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EliminationParams {
    /// Exponent α of the weight (1 − d / 2r_max)^α.
    pub alpha: f32,
    /// Weight limiting: distances below r_min count as r_min, which stops the first
    /// eliminations from being decided by chance close pairs.
    pub weight_limiting: bool,
}

impl Default for EliminationParams {
    fn default() -> Self {
        EliminationParams {
            alpha: 8.0,
            weight_limiting: true,
        }
    }
}

/// The Poisson-disk radius of `target` points spread over a surface of `area` (hexagonal
/// packing): r_max = √(A / (2√3 N)).
pub fn max_radius(area: f64, target: usize) -> f32 {
    (area / (2.0 * 3f64.sqrt() * target.max(1) as f64)).sqrt() as f32
}

/// Indices (ascending) of the `target` points of `points` that elimination keeps, and the
/// smallest distance between two kept points when it is below 2 r_max (as it always is in
/// practice; `None` otherwise).
pub fn eliminate(
    points: &[Vec3],
    target: usize,
    area: f64,
    params: EliminationParams,
) -> (Vec<u32>, Option<f32>) {
    let m = points.len();
    if target >= m {
        return ((0..m as u32).collect(), None);
    }
    let r_max = max_radius(area, target);
    let reach = 2.0 * r_max;
    let r_min = if params.weight_limiting {
        let ratio = target as f32 / m as f32;
        r_max * (1.0 - ratio.powf(1.5)) * 0.65
    } else {
        0.0
    };
    let alpha = params.alpha;
    let integer_alpha =
        (alpha.fract() == 0.0 && (1.0..=16.0).contains(&alpha)).then_some(alpha as i32);
    let weight = |d: f32| {
        let x = (1.0 - d.max(r_min) / reach).max(0.0);
        match integer_alpha {
            Some(k) => x.powi(k),
            None => x.powf(alpha),
        }
    };
    // Work on the points in grid-cell order, so neighbours are close in memory.
    let (grid, pts, order) = PointGrid::new_sorted(points, reach);

    // Neighbour lists (within 2 r_max) in CSR form and the initial weights, built block by
    // block in parallel.
    let blocks: Vec<(Vec<u32>, Vec<u32>, Vec<f32>)> = (0..m)
        .collect::<Vec<_>>()
        .par_chunks(4096)
        .map(|ids| {
            let mut counts = Vec::with_capacity(ids.len());
            let mut list = Vec::with_capacity(ids.len() * 24);
            let mut weights = Vec::with_capacity(ids.len());
            for &i in ids {
                let p = pts[i];
                let before = list.len();
                let mut w = 0.0f32;
                grid.for_each_near(p, |j| {
                    let d2 = p.distance_squared(pts[j as usize]);
                    if j as usize != i && d2 < reach * reach {
                        list.push(j);
                        w += weight(d2.sqrt());
                    }
                });
                counts.push((list.len() - before) as u32);
                weights.push(w);
            }
            (counts, list, weights)
        })
        .collect();
    let mut start = Vec::with_capacity(m + 1);
    start.push(0usize);
    let mut neighbors = Vec::with_capacity(blocks.iter().map(|b| b.1.len()).sum());
    let mut w = Vec::with_capacity(m);
    for (counts, list, weights) in blocks {
        for c in counts {
            start.push(start.last().unwrap() + c as usize);
        }
        neighbors.extend(list);
        w.extend(weights);
    }

    let mut heap = IndexedHeap::new(&w);
    for _ in 0..(m - target) {
        let i = heap.pop_max();
        for &j in &neighbors[start[i]..start[i + 1]] {
            let j = j as usize;
            if heap.contains(j) {
                heap.decrease(j, weight(pts[i].distance(pts[j])));
            }
        }
    }
    // The closest kept pair is within 2 r_max, so the neighbour lists already hold it.
    let min_d2 = (0..m)
        .into_par_iter()
        .filter(|&i| heap.contains(i))
        .map(|i| {
            neighbors[start[i]..start[i + 1]]
                .iter()
                .filter(|&&j| heap.contains(j as usize))
                .map(|&j| pts[i].distance_squared(pts[j as usize]))
                .fold(f32::INFINITY, f32::min)
        })
        .reduce(|| f32::INFINITY, f32::min);
    let mut kept: Vec<u32> = (0..m)
        .filter(|&i| heap.contains(i))
        .map(|i| order[i])
        .collect();
    kept.sort_unstable();
    (kept, min_d2.is_finite().then(|| min_d2.sqrt()))
}

/// A binary max-heap of (weight, point) with each point's slot, so a weight can be lowered
/// in place. Keys live in the heap array itself (no indirection while sifting). Ties go to
/// the lower index, so elimination is fully deterministic.
struct IndexedHeap {
    heap: Vec<(f32, u32)>,
    pos: Vec<u32>,
}

const GONE: u32 = u32::MAX;

impl IndexedHeap {
    fn new(w: &[f32]) -> Self {
        let n = w.len();
        let mut h = IndexedHeap {
            heap: w.iter().enumerate().map(|(i, &x)| (x, i as u32)).collect(),
            pos: (0..n as u32).collect(),
        };
        for i in (0..n / 2).rev() {
            h.sift_down(i);
        }
        h
    }

    #[inline]
    fn above(a: (f32, u32), b: (f32, u32)) -> bool {
        a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
    }

    #[inline]
    fn contains(&self, i: usize) -> bool {
        self.pos[i] != GONE
    }

    fn pop_max(&mut self) -> usize {
        let top = self.heap[0].1;
        let last = self.heap.pop().expect("non-empty heap");
        self.pos[top as usize] = GONE;
        if !self.heap.is_empty() {
            self.heap[0] = last;
            self.pos[last.1 as usize] = 0;
            self.sift_down(0);
        }
        top as usize
    }

    fn decrease(&mut self, i: usize, by: f32) {
        let at = self.pos[i] as usize;
        self.heap[at].0 -= by;
        self.sift_down(at);
    }

    fn sift_down(&mut self, mut at: usize) {
        let n = self.heap.len();
        let item = self.heap[at];
        loop {
            let l = 2 * at + 1;
            if l >= n {
                break;
            }
            let r = l + 1;
            let child = if r < n && Self::above(self.heap[r], self.heap[l]) {
                r
            } else {
                l
            };
            if !Self::above(self.heap[child], item) {
                break;
            }
            self.heap[at] = self.heap[child];
            self.pos[self.heap[at].1 as usize] = at as u32;
            at = child;
        }
        self.heap[at] = item;
        self.pos[item.1 as usize] = at as u32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::min_distance;

    #[test]
    fn keeps_exact_count_and_spreads_points() {
        // Random points in the unit square (a flat "surface" of area 1).
        let mut s = 12345u64;
        let mut next = || {
            s = crate::rng::splitmix64(s);
            crate::rng::unit_f32(s as u32)
        };
        let pts: Vec<Vec3> = (0..5000).map(|_| Vec3::new(next(), next(), 0.0)).collect();
        let (kept, reported) = eliminate(&pts, 1000, 1.0, EliminationParams::default());
        assert_eq!(kept.len(), 1000);
        let chosen: Vec<Vec3> = kept.iter().map(|&i| pts[i as usize]).collect();
        let d_kept = min_distance(&chosen, 0.01).unwrap();
        assert_eq!(reported, Some(d_kept));
        let d_first = min_distance(&pts[..1000], 0.01).unwrap();
        assert!(d_kept > 0.5 * max_radius(1.0, 1000), "{d_kept}");
        assert!(d_kept > 5.0 * d_first, "{d_kept} vs {d_first}");
    }
}
