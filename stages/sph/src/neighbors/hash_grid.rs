//! `hash_grid`: cells of edge = radius hashed into a compact table of 2N buckets
//! (Teschner et al. 2003's primes; the compact, counting-sorted layout of Ihmsen et al.
//! 2011). Unbounded domains cost nothing extra; hash collisions only add candidates that
//! the distance test rejects.

use super::csr::{fill, Blocks, Scan, SyncPtr};
use super::{check_params, within, GridParams, CELL_MARGIN};
use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::{NeighborSearch, Neighborhoods, Result};
use std::sync::atomic::{AtomicU32, Ordering};

/// The hashed-grid search and its reusable buffers.
#[derive(Debug, Default)]
pub struct HashGrid {
    params: GridParams,
    /// Integer cell coordinates of each point.
    cell: Vec<[i32; 3]>,
    /// Bucket of each point.
    bucket_of: Vec<u32>,
    /// Per-bucket counters, then insertion cursors.
    counts: Vec<AtomicU32>,
    /// `starts[b]..starts[b+1]` are bucket b's slots.
    starts: Vec<u32>,
    /// Point index per slot, and its position (read sequentially by the lookup).
    entries: Vec<u32>,
    entry_pos: Vec<Vec3A>,
    blocks: Blocks,
}

/// Largest cell coordinate magnitude; far-away points share the outermost cells.
const COORD_LIMIT: f64 = (1 << 30) as f64;

#[inline]
fn hash(c: [i32; 3], mask: u32) -> u32 {
    let h = (c[0] as u32).wrapping_mul(73_856_093)
        ^ (c[1] as u32).wrapping_mul(19_349_663)
        ^ (c[2] as u32).wrapping_mul(83_492_791);
    h & mask
}

struct Lookup<'a> {
    pos: &'a [Vec3A],
    cell: &'a [[i32; 3]],
    starts: &'a [u32],
    entries: &'a [u32],
    entry_pos: &'a [Vec3A],
    mask: u32,
    r2: f32,
}

impl Scan for Lookup<'_> {
    #[inline]
    fn scan_into(&self, i: usize, list: &mut Vec<u32>) {
        let p = self.pos[i];
        let c = self.cell[i];
        let mut seen = [u32::MAX; 27];
        let mut n_seen = 0;
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let b = hash(
                        [
                            c[0].wrapping_add(dx),
                            c[1].wrapping_add(dy),
                            c[2].wrapping_add(dz),
                        ],
                        self.mask,
                    );
                    // Two of the 27 cells may share a bucket: visit each bucket once.
                    if seen[..n_seen].contains(&b) {
                        continue;
                    }
                    seen[n_seen] = b;
                    n_seen += 1;
                    let (s, e) = (
                        self.starts[b as usize] as usize,
                        self.starts[b as usize + 1] as usize,
                    );
                    for k in s..e {
                        if within(p, self.entry_pos[k], self.r2) {
                            list.push(self.entries[k]);
                        }
                    }
                }
            }
        }
    }
}

impl HashGrid {
    /// A search with these parameters.
    pub fn new(params: GridParams) -> Result<HashGrid> {
        check_params("hash_grid", &params)?;
        Ok(HashGrid {
            params,
            ..Default::default()
        })
    }

    /// Like [`NeighborSearch::find`], but leaves the lists of points where `query` is false
    /// empty.
    pub fn find_where(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        query: &(impl Fn(usize) -> bool + Sync),
        out: &mut Neighborhoods,
    ) {
        let n = positions.len();
        assert!(n < u32::MAX as usize / 4, "too many points for u32 indices");
        if n == 0 || radius.is_nan() || radius <= 0.0 {
            out.reset(n);
            return;
        }
        let table = (2 * n).next_power_of_two().max(64);
        let mask = (table - 1) as u32;
        let inv_cell = if radius.is_finite() {
            1.0 / (radius as f64 * self.params.cell_factor as f64 * CELL_MARGIN)
        } else {
            0.0
        };
        self.cell.resize(n, [0; 3]);
        self.bucket_of.resize(n, 0);
        self.cell
            .par_iter_mut()
            .zip(self.bucket_of.par_iter_mut())
            .zip(positions.par_iter())
            .with_min_len(1024)
            .for_each(|((c, b), &p)| {
                let f = |x: f32| {
                    ((x as f64 * inv_cell)
                        .floor()
                        .clamp(-COORD_LIMIT, COORD_LIMIT)) as i32
                };
                *c = [f(p.x), f(p.y), f(p.z)];
                *b = hash(*c, mask);
            });
        if self.counts.len() != table {
            self.counts = (0..table).map(|_| AtomicU32::new(0)).collect();
        } else {
            self.counts
                .par_iter()
                .with_min_len(4096)
                .for_each(|c| c.store(0, Ordering::Relaxed));
        }
        let counts = &self.counts;
        self.bucket_of.par_iter().with_min_len(1024).for_each(|&b| {
            counts[b as usize].fetch_add(1, Ordering::Relaxed);
        });
        self.starts.resize(table + 1, 0);
        let mut run = 0u32;
        for b in 0..table {
            self.starts[b] = run;
            let c = self.counts[b].load(Ordering::Relaxed);
            // The counter becomes the bucket's insertion cursor.
            self.counts[b].store(run, Ordering::Relaxed);
            run += c;
        }
        self.starts[table] = run;
        self.entries.resize(n, 0);
        self.entry_pos.resize(n, Vec3A::ZERO);
        let (ent, ep) = (
            SyncPtr(self.entries.as_mut_ptr()),
            SyncPtr(self.entry_pos.as_mut_ptr()),
        );
        let counts = &self.counts;
        self.bucket_of
            .par_iter()
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, &b)| {
                let at = counts[b as usize].fetch_add(1, Ordering::Relaxed) as usize;
                // SAFETY: each fetch_add hands out a distinct slot inside 0..n. The order inside
                // a bucket varies between runs, but every list is sorted afterwards, so the
                // output does not.
                unsafe {
                    *ent.get().add(at) = i as u32;
                    *ep.get().add(at) = positions[i];
                }
            });
        let lookup = Lookup {
            pos: positions,
            cell: &self.cell,
            starts: &self.starts,
            entries: &self.entries,
            entry_pos: &self.entry_pos,
            mask,
            r2: radius * radius,
        };
        fill(n, &lookup, query, &mut self.blocks, out);
    }
}

impl NeighborSearch for HashGrid {
    fn name(&self) -> &str {
        "hash_grid"
    }

    fn find(&mut self, positions: &[Vec3A], radius: f32, out: &mut Neighborhoods) {
        self.find_where(positions, radius, &|_| true, out);
    }

    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
}
