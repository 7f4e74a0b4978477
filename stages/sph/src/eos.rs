//! Equations of state: density → pressure.
//!
//! `linear` is Müller's eq. 12, p = k(ρ − ρ0); `tait` is the weakly compressible law of
//! Becker & Teschner 2007, p = B((ρ/ρ0)^γ − 1) with B = ρ0 c²/γ, stiff enough (c ≥ 10× the top
//! flow speed) to keep density within about 1 % of rest.

use serde::Deserialize;
use spherode_core::registry::{parse_params, EosKind};
use spherode_core::{EquationOfState, Error, Registry, Result};

/// Parameters of `linear`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinearParams {
    /// Stiffness k (m²/s², Müller's gas constant); the speed of sound is √k.
    pub k: f32,
    /// Clamp negative pressure to 0 (no tension at free surfaces).
    pub clamp_negative: bool,
}

impl Default for LinearParams {
    fn default() -> Self {
        LinearParams {
            k: 400.0,
            clamp_negative: false,
        }
    }
}

/// Müller's linear equation of state.
#[derive(Debug, Clone, Copy)]
pub struct Linear(LinearParams);

impl Linear {
    /// With these parameters; k must be positive.
    pub fn new(p: LinearParams) -> Result<Linear> {
        if !(p.k > 0.0 && p.k.is_finite()) {
            return Err(bad("linear", format!("k must be positive, got {}", p.k)));
        }
        Ok(Linear(p))
    }
}

impl EquationOfState for Linear {
    fn name(&self) -> &str {
        "linear"
    }

    #[inline]
    fn pressure(&self, density: f32, rest_density: f32) -> f32 {
        let p = self.0.k * (density - rest_density);
        if self.0.clamp_negative {
            p.max(0.0)
        } else {
            p
        }
    }

    fn speed_of_sound(&self, _rest_density: f32) -> f32 {
        self.0.k.sqrt()
    }
}

/// Parameters of `tait`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaitParams {
    /// Numerical speed of sound c (m/s). `None`: the solver picks 10× the expected top speed
    /// √(2 g H) of the scene (standalone default [`TaitParams::DEFAULT_SPEED`]).
    pub speed_of_sound: Option<f32>,
    /// Exponent γ (7 for water).
    pub gamma: f32,
    /// Clamp negative pressure to 0.
    pub clamp_negative: bool,
}

impl TaitParams {
    /// Speed of sound when neither the pipeline nor a scene gives one (m/s).
    pub const DEFAULT_SPEED: f32 = 20.0;
}

impl Default for TaitParams {
    fn default() -> Self {
        TaitParams {
            speed_of_sound: None,
            gamma: 7.0,
            clamp_negative: true,
        }
    }
}

/// The Tait equation of state.
#[derive(Debug, Clone, Copy)]
pub struct Tait {
    c: f32,
    gamma: f32,
    clamp: bool,
    /// γ is an integer in the common case: repeated multiplication beats `powf`.
    int_gamma: Option<u32>,
}

impl Tait {
    /// With these parameters, c and γ positive.
    pub fn new(p: TaitParams) -> Result<Tait> {
        let c = p.speed_of_sound.unwrap_or(TaitParams::DEFAULT_SPEED);
        if !(c > 0.0 && c.is_finite()) {
            return Err(bad(
                "tait",
                format!("speed_of_sound must be positive, got {c}"),
            ));
        }
        if !(p.gamma >= 1.0 && p.gamma.is_finite()) {
            return Err(bad(
                "tait",
                format!("gamma must be at least 1, got {}", p.gamma),
            ));
        }
        let int_gamma = (p.gamma.fract() == 0.0 && p.gamma <= 16.0).then_some(p.gamma as u32);
        Ok(Tait {
            c,
            gamma: p.gamma,
            clamp: p.clamp_negative,
            int_gamma,
        })
    }
}

impl EquationOfState for Tait {
    fn name(&self) -> &str {
        "tait"
    }

    #[inline]
    fn pressure(&self, density: f32, rest_density: f32) -> f32 {
        let x = density / rest_density;
        let xg = match self.int_gamma {
            Some(g) => x.powi(g as i32),
            None => x.powf(self.gamma),
        };
        let b = rest_density * self.c * self.c / self.gamma;
        let p = b * (xg - 1.0);
        if self.clamp {
            p.max(0.0)
        } else {
            p
        }
    }

    fn speed_of_sound(&self, _rest_density: f32) -> f32 {
        self.c
    }
}

fn bad(name: &str, message: String) -> Error {
    Error::StageParams {
        kind: "eos".into(),
        name: name.into(),
        message,
    }
}

/// Registers `linear` and `tait` (kind `eos`).
pub fn register(reg: &mut Registry) {
    reg.builtin::<EosKind>("linear", "Müller eq. 12: p = k(ρ − ρ0)", |params| {
        Ok(Box::new(Linear::new(parse_params(
            "eos", "linear", params,
        )?)?))
    });
    reg.builtin::<EosKind>(
        "tait",
        "Becker & Teschner 2007: p = B((ρ/ρ0)^γ − 1), c ≥ 10× top speed",
        |params| Ok(Box::new(Tait::new(parse_params("eos", "tait", params)?)?)),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_is_linear_and_clamps() {
        let e = Linear::new(LinearParams {
            k: 3.0,
            clamp_negative: false,
        })
        .unwrap();
        assert_eq!(e.pressure(1010.0, 1000.0), 30.0);
        assert_eq!(e.pressure(990.0, 1000.0), -30.0);
        let c = Linear::new(LinearParams {
            k: 3.0,
            clamp_negative: true,
        })
        .unwrap();
        assert_eq!(c.pressure(990.0, 1000.0), 0.0);
        assert!(Linear::new(LinearParams {
            k: -1.0,
            clamp_negative: false
        })
        .is_err());
    }

    #[test]
    fn tait_stiffness_follows_speed_of_sound() {
        let e = Tait::new(TaitParams {
            speed_of_sound: Some(10.0),
            gamma: 7.0,
            clamp_negative: false,
        })
        .unwrap();
        assert_eq!(e.pressure(1000.0, 1000.0), 0.0);
        // dp/dρ at rest = c².
        let dp = (e.pressure(1000.1, 1000.0) - e.pressure(999.9, 1000.0)) / 0.2;
        assert!((dp - 100.0).abs() < 1.0, "{dp}");
        assert_eq!(e.speed_of_sound(1000.0), 10.0);
        let fractional = Tait::new(TaitParams {
            gamma: 7.5,
            ..Default::default()
        })
        .unwrap();
        assert!(fractional.pressure(1010.0, 1000.0) > 0.0);
    }

    #[test]
    fn registry_builds_with_params() {
        let mut r = Registry::new();
        register(&mut r);
        let v: ron::Value =
            ron::from_str("(speed_of_sound: Some(30.0), clamp_negative: false)").unwrap();
        let e = r.create::<EosKind>("tait", &v).unwrap();
        assert_eq!(e.speed_of_sound(1000.0), 30.0);
        let bad: ron::Value = ron::from_str("(stiffness: 3.0)").unwrap();
        assert!(r.create::<EosKind>("linear", &bad).is_err());
    }
}
