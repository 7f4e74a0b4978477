//! The blow-up guard: a run whose particles leave the numbers stops with the step, the time
//! and the particle that failed, on every backend.

use rayon::prelude::*;
use spherode_core::{Error, Particles, Result};

/// When a run counts as blown up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlowUpGuard {
    /// A dynamic particle faster than this (m/s) stops the run (`sph.max_speed`).
    pub max_speed: f32,
}

impl BlowUpGuard {
    /// Fails with [`Error::BlowUp`] naming the first dynamic particle whose position or
    /// velocity is not finite or whose speed exceeds the limit.
    pub fn check(&self, p: &Particles, step: u64, time: f64) -> Result<()> {
        let max = self.max_speed;
        let bad = (0..p.len())
            .into_par_iter()
            .with_min_len(2048)
            .find_first(|&i| {
                p.phase[i].is_dynamic()
                    && !(p.position[i].is_finite()
                        && p.velocity[i].is_finite()
                        && p.velocity[i].length_squared() <= max * max)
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
                        "speed {:.3} m/s exceeds sph.max_speed = {max} m/s",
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
}
