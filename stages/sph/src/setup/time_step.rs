//! The time-step rule, decided once: CFL on c + |v|, the force limit and the viscous limit.

use spherode_core::pipeline::{SphSettings, TimeStep};
use spherode_core::{Error, Result};

/// How each step's dt is chosen; every backend asks this one rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepRule {
    /// Adapt dt each step; otherwise always `dt`.
    pub adaptive: bool,
    /// The fixed step, and the first step when adaptive (s).
    pub dt: f32,
    /// CFL number λ.
    pub cfl: f32,
    /// The smoothing length ℓ = h/2 (m) the limits are written in.
    pub length: f32,
    /// Speed of sound c (m/s).
    pub speed_of_sound: f32,
    /// Largest kinematic viscosity ν (m²/s), bulk or wall friction.
    pub kinematic_viscosity: f32,
    /// Below this the run has become unstable (s).
    pub min_dt: f32,
    /// The largest step taken (s).
    pub max_dt: f32,
}

impl TimeStepRule {
    /// The rule for support radius `h`, speed of sound `c` and wall-friction viscosity
    /// `wall_mu`.
    pub fn new(ts: &TimeStep, h: f32, c: f32, wall_mu: f32, sph: &SphSettings) -> TimeStepRule {
        TimeStepRule {
            adaptive: ts.adaptive,
            dt: ts.dt,
            cfl: ts.cfl,
            length: 0.5 * h,
            speed_of_sound: c,
            kinematic_viscosity: sph.viscosity.max(wall_mu) / sph.rest_density,
            min_dt: ts.min_dt,
            max_dt: ts.max_dt,
        }
    }

    /// The step after one whose fastest particle moved at `v_max` with acceleration `a_max`:
    /// λ ℓ / (c + v_max) (a sound wave riding the flow crosses at c + v), 0.25 √(ℓ/a_max)
    /// and 0.125 ℓ²/ν, clamped to `max_dt`. A step below `min_dt` is a blow-up.
    pub fn next(&self, v_max: f32, a_max: f32, step: u64, time: f64) -> Result<f32> {
        if !self.adaptive {
            return Ok(self.dt);
        }
        let l = self.length;
        let mut dt = self.cfl * l / (self.speed_of_sound + v_max).max(1e-6);
        if a_max > 0.0 {
            dt = dt.min(0.25 * (l / a_max).sqrt());
        }
        if self.kinematic_viscosity > 0.0 {
            dt = dt.min(0.125 * l * l / self.kinematic_viscosity);
        }
        if dt.is_nan() || dt < self.min_dt {
            return Err(Error::BlowUp {
                step,
                time,
                particle: 0,
                reason: format!(
                    "adaptive time step {dt:e} s fell below min_dt = {:e} s",
                    self.min_dt
                ),
            });
        }
        Ok(dt.min(self.max_dt))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cfl_uses_sound_plus_flow_speed() {
        let sph = SphSettings::default();
        let mut ts = sph.time_step;
        ts.max_dt = 1.0;
        let r = TimeStepRule::new(
            &ts,
            0.02,
            20.0,
            0.0,
            &SphSettings {
                viscosity: 0.0,
                ..sph
            },
        );
        let dt = r.next(5.0, 0.0, 1, 0.0).unwrap();
        assert!((dt - ts.cfl * 0.01 / 25.0).abs() < 1e-9, "{dt}");
        assert!(
            r.next(0.0, 1e12, 1, 0.0).is_err(),
            "a runaway force is a blow-up"
        );
    }
}
