//! Example plugin `cole`: Cole's equation of state, the Tait law with a background pressure
//! (Monaghan 1994; Cole 1948):
//!
//! p = B((ρ/ρ0)^γ − 1) + p_b,  B = ρ0 c²/γ,
//!
//! where the background pressure p_b keeps the pressure positive near a free surface
//! (against tensile instability) while dp/dρ at rest stays c². With p_b = 0 and the same c,
//! γ and clamping it is the built-in `tait`.

use serde::Deserialize;
use spherode_plugin_abi::{declare_plugin, PluginEos};
use std::ffi::CStr;

/// Parameters of `cole.tait`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Numerical speed of sound c (m/s).
    pub speed_of_sound: f32,
    /// Exponent γ (7 for water).
    pub gamma: f32,
    /// Background pressure p_b (Pa).
    pub background_pressure: f32,
    /// Clamp negative pressure to 0 (after adding p_b).
    pub clamp_negative: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            speed_of_sound: 20.0,
            gamma: 7.0,
            background_pressure: 0.0,
            clamp_negative: true,
        }
    }
}

/// The Cole equation of state.
pub struct Cole {
    p: Params,
    /// γ as an integer when it is one (repeated multiplication beats `powf`).
    int_gamma: Option<i32>,
}

impl PluginEos for Cole {
    const NAME: &'static CStr = c"tait";
    const SUMMARY: &'static CStr =
        c"Cole: p = B((rho/rho0)^gamma - 1) + p_b, B = rho0 c^2/gamma (plugin)";

    fn new(params: &str) -> Result<Self, String> {
        let p: Params = ron::from_str(params).map_err(|e| format!("cole.tait: bad params: {e}"))?;
        if !(p.speed_of_sound.is_finite() && p.speed_of_sound > 0.0) {
            return Err(format!(
                "cole.tait: speed_of_sound must be positive, got {}",
                p.speed_of_sound
            ));
        }
        if !(p.gamma.is_finite() && p.gamma >= 1.0) {
            return Err(format!(
                "cole.tait: gamma must be at least 1, got {}",
                p.gamma
            ));
        }
        if !p.background_pressure.is_finite() {
            return Err("cole.tait: background_pressure must be finite".into());
        }
        let int_gamma = (p.gamma.fract() == 0.0 && p.gamma <= 16.0).then_some(p.gamma as i32);
        Ok(Cole { p, int_gamma })
    }

    fn pressure(&self, density: f32, rest: f32) -> f32 {
        let x = density / rest;
        let xg = match self.int_gamma {
            Some(g) => x.powi(g),
            None => x.powf(self.p.gamma),
        };
        let b = rest * self.p.speed_of_sound * self.p.speed_of_sound / self.p.gamma;
        let p = b * (xg - 1.0) + self.p.background_pressure;
        if self.p.clamp_negative {
            p.max(0.0)
        } else {
            p
        }
    }

    fn speed_of_sound(&self, _rest: f32) -> f32 {
        self.p.speed_of_sound
    }
}

declare_plugin! {
    name: "cole",
    equations_of_state: [Cole],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_at_rest_is_c_squared_and_background_shifts_it() {
        let e =
            Cole::new("(speed_of_sound: 10.0, background_pressure: 50.0, clamp_negative: false)")
                .unwrap();
        assert_eq!(e.pressure(1000.0, 1000.0), 50.0);
        let dp = (e.pressure(1000.1, 1000.0) - e.pressure(999.9, 1000.0)) / 0.2;
        assert!((dp - 100.0).abs() < 1.0, "{dp}");
        assert!(Cole::new("(gamma: 0.5)").is_err());
        assert!(Cole::new("(stiffness: 1.0)").is_err());
    }
}
