//! The two-pass parallel CSR fill every search shares: count each point's neighbors, prefix
//! sum into offsets, then fill each point's slice. No allocation per point; the buffers of
//! `Neighborhoods` are reused from step to step.

use rayon::prelude::*;
use spherode_core::Neighborhoods;

/// Visits the candidate neighbors of one query point.
pub(crate) trait Scan: Sync {
    /// Calls `emit(j)` for every j within the radius of point `i` (i itself included).
    fn scan<F: FnMut(u32)>(&self, i: usize, emit: F);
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

/// Builds `out` for `n` points. Points where `query(i)` is false get an empty list.
pub(crate) fn fill<S: Scan>(
    n: usize,
    scanner: &S,
    query: &(impl Fn(usize) -> bool + Sync),
    out: &mut Neighborhoods,
) {
    out.offsets.resize(n + 1, 0);
    out.offsets[0] = 0;
    out.offsets[1..].par_iter_mut().with_min_len(GRAIN).enumerate().for_each(|(i, c)| {
        let mut count = 0u32;
        if query(i) {
            scanner.scan(i, |_| count += 1);
        }
        *c = count;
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
    let offsets = &out.offsets;
    let base = SyncPtr(out.indices.as_mut_ptr());
    (0..n).into_par_iter().with_min_len(GRAIN).for_each(|i| {
        let start = offsets[i] as usize;
        let len = offsets[i + 1] as usize - start;
        if len == 0 {
            return;
        }
        // SAFETY: [start, start + len) lies inside `indices` (len = total) and the ranges of
        // different i are disjoint, so no two tasks alias.
        let slice = unsafe { std::slice::from_raw_parts_mut(base.get().add(start), len) };
        let mut k = 0;
        scanner.scan(i, |j| {
            slice[k] = j;
            k += 1;
        });
        debug_assert_eq!(k, len);
        insertion_sort(slice);
    });
}

/// Sorts a short, usually nearly sorted list in place.
#[inline]
fn insertion_sort(s: &mut [u32]) {
    for a in 1..s.len() {
        let v = s[a];
        let mut b = a;
        while b > 0 && s[b - 1] > v {
            s[b] = s[b - 1];
            b -= 1;
        }
        s[b] = v;
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn insertion_sort_sorts() {
        let mut v = [5u32, 1, 4, 4, 0, 9];
        super::insertion_sort(&mut v);
        assert_eq!(v, [0, 1, 4, 4, 5, 9]);
    }
}
