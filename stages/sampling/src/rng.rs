//! Random streams that do not depend on the thread count.
//!
//! Work is cut into fixed-size chunks and chunk `k` draws from its own generator seeded from
//! (seed, stream, k). Which thread runs a chunk then cannot change a single number.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

/// Samples per chunk: big enough to amortise the generator set-up, small enough to balance.
pub(crate) const CHUNK: usize = 8192;

/// The generator for chunk `chunk` of stream `stream` (one stream per use of randomness).
pub(crate) fn chunk_rng(seed: u64, stream: u64, chunk: u64) -> Pcg64Mcg {
    let s = splitmix64(seed ^ splitmix64(stream.wrapping_mul(0xD1B5_4A32_D192_ED03) ^ chunk));
    Pcg64Mcg::seed_from_u64(s)
}

/// SplitMix64 finaliser: a cheap bijective hash that decorrelates nearby seeds.
pub(crate) fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// A uniform float in [0, 1) from 32 random bits (24 used, all representable).
#[inline]
pub(crate) fn unit_f32(bits: u32) -> f32 {
    (bits >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A uniform double in [0, 1) from 64 random bits (53 used).
#[inline]
pub(crate) fn unit_f64(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// A uniform index in 0..n from 32 random bits (Lemire's multiply, bias below n / 2³²).
#[inline]
pub(crate) fn index_below(bits: u32, n: usize) -> usize {
    ((bits as u64 * n as u64) >> 32) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    #[test]
    fn streams_differ_and_repeat() {
        let a = chunk_rng(1, 0, 0).next_u64();
        assert_eq!(a, chunk_rng(1, 0, 0).next_u64());
        assert_ne!(a, chunk_rng(1, 0, 1).next_u64());
        assert_ne!(a, chunk_rng(1, 1, 0).next_u64());
        assert_ne!(a, chunk_rng(2, 0, 0).next_u64());
        assert!(unit_f32(u32::MAX) < 1.0 && unit_f64(u64::MAX) < 1.0);
        assert_eq!(index_below(u32::MAX, 10), 9);
    }
}
