//! All pairs: O(N²), obviously correct; the oracle the grids are tested against.

use super::csr::{fill, Blocks, Scan};
use super::within;
use glam::Vec3A;
use spherode_core::{NeighborSearch, Neighborhoods};

/// Tests every pair (in parallel over query points).
#[derive(Debug, Default)]
pub struct BruteForce {
    blocks: Blocks,
}

struct Pairs<'a> {
    pos: &'a [Vec3A],
    r2: f32,
}

impl Scan for Pairs<'_> {
    #[inline]
    fn scan_into(&self, i: usize, list: &mut Vec<u32>) {
        let p = self.pos[i];
        for (j, &q) in self.pos.iter().enumerate() {
            if within(p, q, self.r2) {
                list.push(j as u32);
            }
        }
    }
}

impl BruteForce {
    /// Like [`NeighborSearch::find`], but leaves the lists of points where `query` is false
    /// empty (the solver skips wall particles this way).
    pub fn find_where(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        query: &(impl Fn(usize) -> bool + Sync),
        out: &mut Neighborhoods,
    ) {
        let s = Pairs {
            pos: positions,
            r2: radius * radius,
        };
        fill(positions.len(), &s, query, &mut self.blocks, out);
    }
}

impl NeighborSearch for BruteForce {
    fn name(&self) -> &str {
        "brute_force"
    }

    fn find(&mut self, positions: &[Vec3A], radius: f32, out: &mut Neighborhoods) {
        self.find_where(positions, radius, &|_| true, out);
    }

    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
}
