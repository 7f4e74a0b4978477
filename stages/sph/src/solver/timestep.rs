//! After a step: the extremes the time-step rule needs, and the density error.

use super::config::Config;
use rayon::prelude::*;
use spherode_core::{Particles, Phase};

/// Largest speed and acceleration among dynamic particles (exact, order independent).
pub(crate) fn extremes(p: &Particles) -> (f32, f32) {
    let (v2, a2) = (0..p.len())
        .into_par_iter()
        .with_min_len(2048)
        .filter(|&i| p.phase[i].is_dynamic())
        .map(|i| {
            (
                p.velocity[i].length_squared(),
                p.acceleration[i].length_squared(),
            )
        })
        .reduce(|| (0.0f32, 0.0f32), |a, b| (a.0.max(b.0), a.1.max(b.1)));
    (v2.sqrt(), a2.sqrt())
}

/// Mean |ρ − ρ0_i| / ρ0_i over fluid particles, summed in fixed chunks so the figure is the
/// same on any number of threads. `buf` holds the chunk sums.
pub(crate) fn density_error(p: &Particles, cfg: &Config, buf: &mut Vec<(f64, u32)>) -> f32 {
    const CHUNK: usize = 4096;
    let n = p.len();
    (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut s = 0.0f64;
            let mut k = 0u32;
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                if p.phase[i] == Phase::Fluid {
                    let rest = cfg.rho0;
                    s += ((p.density[i] - rest).abs() / rest) as f64;
                    k += 1;
                }
            }
            (s, k)
        })
        .collect_into_vec(buf);
    let (s, k) = buf.iter().fold((0.0, 0u32), |a, b| (a.0 + b.0, a.1 + b.1));
    if k == 0 {
        0.0
    } else {
        (s / k as f64) as f32
    }
}
