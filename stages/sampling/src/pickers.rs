//! The three ways to choose a triangle in proportion to its area.
//!
//! `seed_linear` is the original design's walk (kept to show what the others gain), `cdf` a
//! binary search over cumulative areas, `alias` Walker/Vose's O(1) table.

use crate::rng::{index_below, unit_f64};
use crate::surface::TrianglePicker;
use rand::RngCore;
use rand_pcg::Pcg64Mcg;

/// The original algorithm: normalise the areas, draw a value, walk the triangles summing
/// proportional areas until the sum exceeds it, else pick a random triangle. O(T) per
/// sample. The draw is a full-precision double, not the deck's integer 0–99, which could not
/// reach triangles smaller than 1 % of the area in proportion.
#[derive(Debug, Clone)]
pub struct LinearPicker {
    normalized: Vec<f64>,
}

impl LinearPicker {
    /// From triangle areas (not all zero).
    pub fn new(areas: &[f64]) -> Self {
        let total: f64 = areas.iter().sum();
        LinearPicker {
            normalized: areas.iter().map(|a| a / total).collect(),
        }
    }
}

impl TrianglePicker for LinearPicker {
    fn pick(&self, rng: &mut Pcg64Mcg) -> usize {
        let r = unit_f64(rng.next_u64());
        let mut acc = 0.0;
        for (i, a) in self.normalized.iter().enumerate() {
            acc += a;
            if acc > r {
                return i;
            }
        }
        // Rounding left the running sum just below r: the deck's fallback.
        index_below(rng.next_u32(), self.normalized.len())
    }
}

/// Cumulative areas and a binary search: O(log T) per sample.
#[derive(Debug, Clone)]
pub struct CdfPicker {
    cumulative: Vec<f64>,
}

impl CdfPicker {
    /// From triangle areas (not all zero).
    pub fn new(areas: &[f64]) -> Self {
        let mut acc = 0.0;
        let cumulative = areas
            .iter()
            .map(|a| {
                acc += a;
                acc
            })
            .collect();
        CdfPicker { cumulative }
    }
}

impl TrianglePicker for CdfPicker {
    fn pick(&self, rng: &mut Pcg64Mcg) -> usize {
        let total = *self.cumulative.last().expect("non-empty");
        let r = unit_f64(rng.next_u64()) * total;
        // First triangle whose cumulative area exceeds r; zero-area ones are never chosen.
        self.cumulative
            .partition_point(|&c| c <= r)
            .min(self.cumulative.len() - 1)
    }
}

#[derive(Debug, Clone, Copy)]
struct AliasEntry {
    /// Keep this column with probability threshold / 2³².
    threshold: u64,
    alias: u32,
}

/// Walker's alias method with Vose's stable construction: one random word per pick.
#[derive(Debug, Clone)]
pub struct AliasPicker {
    table: Vec<AliasEntry>,
}

impl AliasPicker {
    /// From triangle areas (not all zero).
    pub fn new(areas: &[f64]) -> Self {
        let n = areas.len();
        let total: f64 = areas.iter().sum();
        let mut scaled: Vec<f64> = areas.iter().map(|a| a * n as f64 / total).collect();
        let mut table = vec![
            AliasEntry {
                threshold: 1 << 32,
                alias: 0
            };
            n
        ];
        let (mut small, mut large): (Vec<usize>, Vec<usize>) =
            (0..n).partition(|&i| scaled[i] < 1.0);
        while let (Some(s), Some(&l)) = (small.pop(), large.last()) {
            table[s] = AliasEntry {
                threshold: to_threshold(scaled[s]),
                alias: l as u32,
            };
            scaled[l] = (scaled[l] + scaled[s]) - 1.0;
            if scaled[l] < 1.0 {
                large.pop();
                small.push(l);
            }
        }
        // Whatever is left is 1 up to rounding: keep it always.
        for i in small.into_iter().chain(large) {
            table[i] = AliasEntry {
                threshold: 1 << 32,
                alias: i as u32,
            };
        }
        AliasPicker { table }
    }
}

fn to_threshold(p: f64) -> u64 {
    (p.clamp(0.0, 1.0) * 4_294_967_296.0) as u64
}

impl TrianglePicker for AliasPicker {
    #[inline]
    fn pick(&self, rng: &mut Pcg64Mcg) -> usize {
        let bits = rng.next_u64();
        let column = index_below((bits >> 32) as u32, self.table.len());
        let e = self.table[column];
        if (bits as u32 as u64) < e.threshold {
            column
        } else {
            e.alias as usize
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn frequencies<P: TrianglePicker>(p: &P, n: usize) -> Vec<f64> {
        let mut rng = Pcg64Mcg::seed_from_u64(7);
        let mut counts = vec![0usize; n];
        let draws = 200_000;
        for _ in 0..draws {
            counts[p.pick(&mut rng)] += 1;
        }
        counts.iter().map(|&c| c as f64 / draws as f64).collect()
    }

    #[test]
    fn all_pickers_follow_the_areas() {
        let areas = [1.0, 0.0, 3.0, 0.5, 5.5];
        let expect: Vec<f64> = areas.iter().map(|a| a / 10.0).collect();
        for f in [
            frequencies(&LinearPicker::new(&areas), 5),
            frequencies(&CdfPicker::new(&areas), 5),
            frequencies(&AliasPicker::new(&areas), 5),
        ] {
            assert_eq!(f[1], 0.0, "zero-area triangle was picked");
            for (got, want) in f.iter().zip(&expect) {
                assert!((got - want).abs() < 0.005, "{f:?} vs {expect:?}");
            }
        }
    }
}
