//! A parallel, stable LSD radix sort of (key, value) pairs with 8-bit digits.
//!
//! Stable sorting has one answer, so the result does not depend on how the work is split
//! among threads: the neighbor search stays deterministic.

use super::csr::SyncPtr;
use rayon::prelude::*;

/// Scratch buffers kept between sorts.
#[derive(Debug, Default)]
pub(crate) struct RadixSorter {
    keys: Vec<u32>,
    vals: Vec<u32>,
    hist: Vec<[u32; 256]>,
}

impl RadixSorter {
    /// Sorts `keys` ascending, carrying `vals` along; equal keys keep their input order.
    /// Only the digits needed for `max_key` are sorted.
    pub fn sort(&mut self, keys: &mut Vec<u32>, vals: &mut Vec<u32>, max_key: u32) {
        let n = keys.len();
        debug_assert_eq!(n, vals.len());
        if n < 2 {
            return;
        }
        let bits = 32 - max_key.leading_zeros();
        let passes = bits.div_ceil(8);
        let chunks = (n / 16_384).clamp(1, 64);
        let chunk_len = n.div_ceil(chunks);
        self.keys.resize(n, 0);
        self.vals.resize(n, 0);
        self.hist.resize(chunks, [0; 256]);
        for pass in 0..passes {
            let shift = pass * 8;
            let src_k: &[u32] = keys;
            self.hist.par_iter_mut().enumerate().for_each(|(c, h)| {
                *h = [0; 256];
                let end = ((c + 1) * chunk_len).min(n);
                for &k in &src_k[(c * chunk_len).min(n)..end] {
                    h[((k >> shift) & 0xff) as usize] += 1;
                }
            });
            // Exclusive prefix over (digit, chunk): chunk c's digit d goes after all smaller
            // digits and after the same digit of earlier chunks.
            let mut running = 0u32;
            for d in 0..256 {
                for h in self.hist.iter_mut() {
                    let c = h[d];
                    h[d] = running;
                    running += c;
                }
            }
            let dk = SyncPtr(self.keys.as_mut_ptr());
            let dv = SyncPtr(self.vals.as_mut_ptr());
            let src_v: &[u32] = vals;
            self.hist.par_iter_mut().enumerate().for_each(|(c, h)| {
                let start = (c * chunk_len).min(n);
                let end = ((c + 1) * chunk_len).min(n);
                for idx in start..end {
                    let k = src_k[idx];
                    let d = ((k >> shift) & 0xff) as usize;
                    let at = h[d] as usize;
                    h[d] += 1;
                    // SAFETY: the prefix sums give every (chunk, digit) a disjoint range of
                    // destination slots inside 0..n.
                    unsafe {
                        *dk.get().add(at) = k;
                        *dv.get().add(at) = src_v[idx];
                    }
                }
            });
            std::mem::swap(keys, &mut self.keys);
            std::mem::swap(vals, &mut self.vals);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorts_stably() {
        let mut keys: Vec<u32> = (0..100_000u32)
            .map(|i| (i.wrapping_mul(2_654_435_761)) % 70_000)
            .collect();
        let mut vals: Vec<u32> = (0..100_000).collect();
        let mut expect: Vec<(u32, u32)> = keys.iter().copied().zip(vals.iter().copied()).collect();
        expect.sort_by_key(|&(k, _)| k);
        RadixSorter::default().sort(&mut keys, &mut vals, 69_999);
        let got: Vec<(u32, u32)> = keys.into_iter().zip(vals).collect();
        assert_eq!(got, expect);
    }
}
