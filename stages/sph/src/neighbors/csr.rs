//! The two-pass parallel CSR fill every search shares: count each point's neighbors (keeping
//! the lists per block of points), prefix sum into offsets, then fill `indices` block by block.
//! No allocation per point; all buffers are reused from step to step.

use rayon::prelude::*;
use spherode_core::Neighborhoods;

/// Visits the candidate neighbors of one query point.
pub(crate) trait Scan: Sync {
    /// Appends every j within the radius of point `i` (i itself included) to `list`.
    fn scan_into(&self, i: usize, list: &mut Vec<u32>);

    /// What [`fill`] does to the order each list comes out in.
    fn order(&self) -> ListOrder {
        ListOrder::Sort
    }
}

/// The order of the lists [`fill`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ListOrder {
    /// Each list sorted ascending.
    Sort,
    /// The scanner's lists are ascending already, so they need no sort (a filter over
    /// sorted lists: checking a sorted list still cost 3.6 % of a `bench_32k` step, whose
    /// lists are filtered every step). Debug builds check it.
    Ascending,
    /// Left in the order the scanner found them, for callers that read a list as a set and
    /// whose sums need only run in the same order on every run (the cell table's order is
    /// fixed by the positions): sorting each list cost the splash scene's DFSPH step 2.4 ms of
    /// its 10 ms search.
    AsFound,
}

/// Points per rayon task: large enough to amortize scheduling, small enough to balance.
const GRAIN: usize = 256;

/// A raw pointer that may cross threads; each task writes a disjoint range through it.
#[derive(Clone, Copy)]
pub(crate) struct SyncPtr<T>(pub *mut T);
// SAFETY: users guarantee that concurrent writes through the pointer never overlap.
unsafe impl<T> Send for SyncPtr<T> {}
unsafe impl<T> Sync for SyncPtr<T> {}

impl<T> SyncPtr<T> {
    /// The pointer (a method, so closures capture the whole `Send + Sync` wrapper).
    #[inline(always)]
    pub fn get(self) -> *mut T {
        self.0
    }
}

/// Per-block buffers the count pass writes neighbor lists into, kept between searches so a
/// step allocates nothing once they have grown.
#[derive(Debug, Default)]
pub(crate) struct Blocks {
    lists: Vec<Vec<u32>>,
    starts: Vec<usize>,
}

/// Builds `out` for `n` points. Points where `query(i)` is false get an empty list.
///
/// Two passes: the count pass scans each block of [`GRAIN`] points once, storing each list
/// (in the scanner's [`Scan::order`]) in the block's buffer and its length
/// in `offsets`; after the prefix sum the fill pass copies every block to its place in
/// `indices`. The distance tests run once.
pub(crate) fn fill<S: Scan>(
    n: usize,
    scanner: &S,
    query: &(impl Fn(usize) -> bool + Sync),
    blocks: &mut Blocks,
    out: &mut Neighborhoods,
) {
    let nblocks = n.div_ceil(GRAIN);
    if blocks.lists.len() < nblocks {
        blocks.lists.resize_with(nblocks, Vec::new);
    }
    let order = scanner.order();
    out.offsets.resize(n + 1, 0);
    out.offsets[0] = 0;
    blocks.lists[..nblocks]
        .par_iter_mut()
        .zip(out.offsets[1..].par_chunks_mut(GRAIN))
        .enumerate()
        .for_each(|(b, (list, counts))| {
            list.clear();
            for (k, c) in counts.iter_mut().enumerate() {
                let i = b * GRAIN + k;
                let start = list.len();
                if query(i) {
                    scanner.scan_into(i, list);
                    // The standard library's small-slice sort: the same order as the insertion
                    // sort it replaced, 4–7 % less of a split search on the splash scene at
                    // 0.4 s, whose lists the flow has shuffled since the last reorder.
                    match order {
                        ListOrder::Sort => list[start..].sort_unstable(),
                        ListOrder::Ascending => {
                            debug_assert!(list[start..].is_sorted(), "list {i} is not ascending")
                        }
                        ListOrder::AsFound => {}
                    }
                }
                *c = (list.len() - start) as u32;
            }
        });
    let mut total = 0u32;
    for o in out.offsets.iter_mut().skip(1) {
        total += *o;
        *o = total;
    }
    let total = total as usize;
    // Grow without re-zeroing what is already there: every slot is overwritten below.
    if out.indices.len() < total {
        out.indices.resize(total, 0);
    } else {
        out.indices.truncate(total);
    }
    blocks.starts.clear();
    blocks
        .starts
        .extend((0..nblocks).map(|b| out.offsets[b * GRAIN] as usize));
    let base = SyncPtr(out.indices.as_mut_ptr());
    let starts = &blocks.starts;
    blocks.lists[..nblocks]
        .par_iter()
        .enumerate()
        .for_each(|(b, list)| {
            // SAFETY: block b's lists occupy [starts[b], starts[b] + list.len()) of `indices`
            // (the prefix sum of the counts), disjoint from every other block's range.
            unsafe {
                std::ptr::copy_nonoverlapping(list.as_ptr(), base.get().add(starts[b]), list.len())
            };
        });
}
