//! The RON parameters of the erosion models, with the defaults the demo is tuned for.
//!
//! The material's numbers (τc, M, grain size and density) belong to the erosion law and to
//! the grains' settling; the models' own parameters say how stress is measured and how mass
//! moves. [`super::create_model`] fills `settling_speed` from the scene's solid material.

use serde::{Deserialize, Serialize};
use spherode_core::{Error, Result};

spherode_core::string_enum! {
    /// How a solid particle's shear stress is measured.
    pub enum StressSource {
        /// From the near-wall flow: τ = max(μ|ū_t|/d̄, ρ0·C_f·|ū_t|²) (zero in still water).
        #[default]
        Velocity => "velocity",
        /// From the solver's traction: its tangential part per particle area.
        Traction => "traction",
    }
}

/// Default friction coefficient C_f of the quadratic (turbulent) wall friction law, a value
/// typical of flow over a rough bed.
pub const DEFAULT_FRICTION: f32 = 0.01;

/// How a model measures the shear stress on the bed; all of `shear_threshold`'s parameters.
/// How fast that stress erodes is the erosion law's business (`erosion.law`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StressParams {
    /// How the shear stress is measured.
    pub stress: StressSource,
    /// Friction coefficient C_f of the quadratic wall friction law (for `velocity`).
    pub friction_coefficient: f32,
}

/// Parameters of `shear_threshold`: only how the stress is measured.
pub type ShearThresholdParams = StressParams;

impl Default for StressParams {
    fn default() -> Self {
        StressParams {
            stress: StressSource::default(),
            friction_coefficient: DEFAULT_FRICTION,
        }
    }
}

impl StressParams {
    /// Refuses values that make no physical sense, naming the key.
    pub fn validate(&self) -> Result<()> {
        non_negative(
            "shear_threshold",
            "friction_coefficient",
            self.friction_coefficient,
        )
    }
}

/// Parameters of `sediment_transport` (after Krištof et al. 2009).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SedimentTransportParams {
    /// How the shear stress is measured.
    pub stress: StressSource,
    /// Friction coefficient C_f of the quadratic wall friction law (for `velocity`).
    pub friction_coefficient: f32,
    /// Share of each eroded increment that goes into suspension in the neighbouring fluid
    /// (0..1, below 1 so a solid particle never reaches zero mass); the rest stays with the
    /// particle and leaves with it as a `Sediment` grain when its erodible mass is spent.
    pub suspended_fraction: f32,
    /// Transport capacity K_c (s/m): a fluid particle of mass m moving at speed |v| carries
    /// up to K_c·|v|·m of sediment; what it carries beyond that settles out.
    pub capacity: f32,
    /// Speed w_s (m/s) at which suspended sediment above capacity sinks through the fluid
    /// toward the bed and deposits on it. Default: Ferguson & Church (2004) for the solid
    /// material's grains in the pipeline's fluid (filled in by `create_model`).
    pub settling_speed: f32,
    /// A `Sediment` grain slower than this (m/s) that rests on the bed becomes `Solid` again.
    pub deposition_speed: f32,
    /// How long (s) a grain must stay slow and in contact before it deposits; keeps a grain
    /// that has just detached from re-freezing at once.
    pub rest_time: f32,
    /// Distance (in spacings) within which a grain touches a bed particle.
    pub contact_distance: f32,
    /// Grains may also deposit on the tank walls (the floor), not only on erodible solid.
    pub deposit_on_walls: bool,
}

impl Default for SedimentTransportParams {
    fn default() -> Self {
        SedimentTransportParams {
            stress: StressSource::default(),
            friction_coefficient: DEFAULT_FRICTION,
            suspended_fraction: 0.5,
            capacity: 0.05,
            settling_speed: 0.05,
            deposition_speed: 0.1,
            rest_time: 0.05,
            contact_distance: 1.5,
            deposit_on_walls: true,
        }
    }
}

impl SedimentTransportParams {
    /// Refuses values that make no physical sense, naming the key.
    pub fn validate(&self) -> Result<()> {
        let n = "sediment_transport";
        non_negative(n, "friction_coefficient", self.friction_coefficient)?;
        non_negative(n, "capacity", self.capacity)?;
        non_negative(n, "settling_speed", self.settling_speed)?;
        non_negative(n, "deposition_speed", self.deposition_speed)?;
        non_negative(n, "rest_time", self.rest_time)?;
        if !(self.suspended_fraction >= 0.0 && self.suspended_fraction < 1.0) {
            return Err(bad(
                n,
                format!(
                    "suspended_fraction must lie in [0, 1), got {}",
                    self.suspended_fraction
                ),
            ));
        }
        if !(self.contact_distance > 0.0 && self.contact_distance <= 2.0) {
            return Err(bad(
                n,
                format!(
                    "contact_distance must lie in (0, 2] spacings, got {}",
                    self.contact_distance
                ),
            ));
        }
        Ok(())
    }

    /// How the stress is measured, shared with `shear_threshold`.
    pub fn shear(&self) -> StressParams {
        StressParams {
            stress: self.stress,
            friction_coefficient: self.friction_coefficient,
        }
    }
}

fn non_negative(name: &str, key: &str, v: f32) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(bad(
            name,
            format!("{key} must be finite and not negative, got {v}"),
        ))
    }
}

fn bad(name: &str, message: String) -> Error {
    Error::StageParams {
        kind: "erosion".into(),
        name: name.into(),
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate() {
        SedimentTransportParams::default().validate().unwrap();
        ShearThresholdParams::default().validate().unwrap();
    }

    #[test]
    fn nonsense_is_refused_with_the_key() {
        let s = SedimentTransportParams {
            suspended_fraction: 1.0,
            ..Default::default()
        };
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("suspended_fraction"));
        let t = ShearThresholdParams {
            friction_coefficient: -1.0,
            ..Default::default()
        };
        assert!(t
            .validate()
            .unwrap_err()
            .to_string()
            .contains("friction_coefficient"));
    }
}
