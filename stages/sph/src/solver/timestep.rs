//! After a step: the blow-up guard, the statistics, and the next adaptive time step.

use super::config::Config;
use rayon::prelude::*;
use spherode_core::pipeline::TimeStep;
use spherode_core::{Error, Particles, Phase, Result};

/// Fails with [`Error::BlowUp`] naming the first dynamic particle whose position or velocity
/// is not finite or whose speed exceeds `max_speed`.
pub(crate) fn guard(p: &Particles, max_speed: f32, step: u64, time: f64) -> Result<()> {
    let bad = (0..p.len())
        .into_par_iter()
        .with_min_len(2048)
        .find_first(|&i| {
            p.phase[i].is_dynamic()
                && !(p.position[i].is_finite()
                    && p.velocity[i].is_finite()
                    && p.velocity[i].length_squared() <= max_speed * max_speed)
        });
    match bad {
        None => Ok(()),
        Some(i) => {
            let (x, v) = (p.position[i], p.velocity[i]);
            let reason = if !x.is_finite() {
                format!("position is not finite ({x})")
            } else if !v.is_finite() {
                format!("velocity is not finite ({v})")
            } else {
                format!(
                    "speed {:.3} m/s exceeds sph.max_speed = {max_speed} m/s",
                    v.length()
                )
            };
            Err(Error::BlowUp {
                step,
                time,
                particle: i,
                reason,
            })
        }
    }
}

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
                    let rest = cfg.rest_density(p.phase[i], p.mass[i]);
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

/// The next step: CFL λ·ℓ/max(c, v_max) with ℓ = h/2 the smoothing length, the force limit
/// 0.25·√(ℓ/a_max) and the viscous limit 0.125·ℓ²ρ0/μ, clamped to `max_dt`; a step below
/// `min_dt` means the run has become unstable.
pub(crate) fn next_dt(
    ts: &TimeStep,
    cfg: &Config,
    v_max: f32,
    a_max: f32,
    step: u64,
    time: f64,
) -> Result<f32> {
    if !ts.adaptive {
        return Ok(ts.dt);
    }
    let l = 0.5 * cfg.h;
    let mut dt = ts.cfl * l / cfg.c.max(v_max).max(1e-6);
    if a_max > 0.0 {
        dt = dt.min(0.25 * (l / a_max).sqrt());
    }
    let nu = (cfg.mu.max(cfg.wall_mu)) / cfg.rho0;
    if nu > 0.0 {
        dt = dt.min(0.125 * l * l / nu);
    }
    if dt.is_nan() || dt < ts.min_dt {
        return Err(Error::BlowUp {
            step,
            time,
            particle: 0,
            reason: format!(
                "adaptive time step {dt:e} s fell below min_dt = {:e} s",
                ts.min_dt
            ),
        });
    }
    Ok(dt.min(ts.max_dt))
}
