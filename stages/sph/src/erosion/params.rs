//! The RON parameters of the erosion models, with the defaults the demo is tuned for.
//!
//! Particles do not record which solid they were sampled from, so the material numbers that
//! act per particle during the run (critical stress, erodibility) are model parameters.
//! [`super::create_model`] fills any that the pipeline leaves out from the scene's
//! `solids[..].material`, so a pipeline states a material once, where the solid is. The
//! material's density (particle mass) and erodible fraction (initial erodible mass) act when
//! `build_world` makes the solid particles.

use serde::{Deserialize, Serialize};
use spherode_core::pipeline::Material;
use spherode_core::{Error, Result};

spherode_core::string_enum! {
    /// How a solid particle's shear stress is measured.
    pub enum StressSource {
        /// From the near-wall flow: τ = μ|ū_t|/d̄ + ρ0·C_f·|ū_t|² (zero in still water).
        #[default]
        Velocity => "velocity",
        /// From the solver's traction: its tangential part per particle area.
        Traction => "traction",
    }
}

/// Default friction coefficient C_f of the quadratic (turbulent) wall friction law, a value
/// typical of flow over a rough bed.
pub const DEFAULT_FRICTION: f32 = 0.01;

/// Parameters of `shear_threshold`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShearThresholdParams {
    /// Critical shear stress τ_c (Pa): a solid particle under less tangential stress keeps
    /// all its mass. Default: [`Material`]'s.
    pub critical_stress: f32,
    /// Erodibility k (kg/(m²·s·Pa), i.e. s/m): erodible mass lost per particle area and second
    /// per pascal above τ_c. Default: [`Material`]'s.
    pub erodibility: f32,
    /// How the shear stress is measured.
    pub stress: StressSource,
    /// Friction coefficient C_f of the quadratic wall friction law (for `velocity`).
    pub friction_coefficient: f32,
}

impl Default for ShearThresholdParams {
    fn default() -> Self {
        let m = Material::default();
        ShearThresholdParams {
            critical_stress: m.critical_stress,
            erodibility: m.erodibility,
            stress: StressSource::default(),
            friction_coefficient: DEFAULT_FRICTION,
        }
    }
}

impl ShearThresholdParams {
    /// Refuses values that make no physical sense, naming the key.
    pub fn validate(&self) -> Result<()> {
        let n = "shear_threshold";
        non_negative(n, "critical_stress", self.critical_stress)?;
        non_negative(n, "erodibility", self.erodibility)?;
        non_negative(n, "friction_coefficient", self.friction_coefficient)
    }
}

/// Parameters of `sediment_transport` (after Krištof et al. 2009).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SedimentTransportParams {
    /// Critical shear stress τ_c (Pa). Default: [`Material`]'s.
    pub critical_stress: f32,
    /// Erodibility k (kg/(m²·s·Pa)). Default: [`Material`]'s.
    pub erodibility: f32,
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
    /// Speed (m/s) at which suspended sediment above capacity sinks through the fluid toward
    /// the bed and deposits on it.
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
        let m = Material::default();
        SedimentTransportParams {
            critical_stress: m.critical_stress,
            erodibility: m.erodibility,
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
        non_negative(n, "critical_stress", self.critical_stress)?;
        non_negative(n, "erodibility", self.erodibility)?;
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

    /// The erosion part alone, shared with `shear_threshold`.
    pub fn shear(&self) -> ShearThresholdParams {
        ShearThresholdParams {
            critical_stress: self.critical_stress,
            erodibility: self.erodibility,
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
    fn defaults_follow_the_material_defaults_and_validate() {
        let m = Material::default();
        let s = SedimentTransportParams::default();
        assert_eq!(s.critical_stress, m.critical_stress);
        assert_eq!(s.erodibility, m.erodibility);
        s.validate().unwrap();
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
            erodibility: -1.0,
            ..Default::default()
        };
        assert!(t
            .validate()
            .unwrap_err()
            .to_string()
            .contains("erodibility"));
    }
}
