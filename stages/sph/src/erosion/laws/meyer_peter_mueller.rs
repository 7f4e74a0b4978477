//! `meyer_peter_mueller`: non-cohesive beds. The Shields number θ = τ / ((ρs − ρ) g d)
//! against the critical θc of the grain (Soulsby & Whitehouse 1997); above it the bed-load
//! flux of Meyer-Peter & Müller (1948), q = a (θ − θc)^b √((s − 1) g d³) (m²/s, volume per
//! width), which a particle bed takes up as a pick-up rate E = ρs q / ℓ over the distance ℓ
//! a grain travels per hop (Einstein 1950; ℓ ≈ 100 d), so that in equilibrium (as much
//! settles as is picked up over ℓ) the bed carries q.

use super::positive;
use super::settling::soulsby_whitehouse_critical_shields;
use serde::{Deserialize, Serialize};
use spherode_core::Result;

/// Parameters of `meyer_peter_mueller`. The grain's and fluid's numbers default to the
/// solid material's and the `sph` section's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeyerPeterMuellerParams {
    /// Grain diameter d (m).
    pub grain_diameter: f32,
    /// Grain density ρs (kg/m³).
    pub grain_density: f32,
    /// Fluid density ρ (kg/m³).
    pub fluid_density: f32,
    /// Fluid kinematic viscosity ν (m²/s), for D* and so θc.
    pub kinematic_viscosity: f32,
    /// |g| (m/s²).
    pub gravity: f32,
    /// The coefficient a of q* = a (θ − θc)^b (8 in Meyer-Peter & Müller 1948).
    pub coefficient: f32,
    /// The exponent b (1.5).
    pub exponent: f32,
    /// The hop length ℓ in grain diameters (100, Einstein 1950).
    pub step_length: f32,
    /// θc; the Soulsby–Whitehouse curve's value for the grain when left out.
    pub critical_shields: Option<f32>,
}

impl Default for MeyerPeterMuellerParams {
    /// Fine sand (0.2 mm quartz) in water at 20 °C, with Meyer-Peter & Müller's constants.
    fn default() -> Self {
        MeyerPeterMuellerParams {
            grain_diameter: 0.2e-3,
            grain_density: 2650.0,
            fluid_density: 1000.0,
            kinematic_viscosity: 1.0e-6,
            gravity: 9.81,
            coefficient: 8.0,
            exponent: 1.5,
            step_length: 100.0,
            critical_shields: None,
        }
    }
}

/// The `meyer_peter_mueller` law, its constants folded once.
#[derive(Debug, Clone)]
pub struct MeyerPeterMueller {
    params: MeyerPeterMuellerParams,
    /// θc in force.
    theta_c: f32,
    /// (ρs − ρ) g d (Pa): τ per unit Shields number.
    stress_scale: f32,
    /// ρs √((s − 1) g d³) a / ℓ (kg/(m²·s)): E per unit (θ − θc)^b.
    rate_scale: f32,
}

impl MeyerPeterMueller {
    /// The law for these numbers; every one must be positive and the grain heavier than the
    /// fluid.
    pub fn new(params: MeyerPeterMuellerParams) -> Result<Self> {
        let n = "meyer_peter_mueller";
        let q = &params;
        for (key, v) in [
            ("grain_diameter", q.grain_diameter),
            ("grain_density", q.grain_density),
            ("fluid_density", q.fluid_density),
            ("kinematic_viscosity", q.kinematic_viscosity),
            ("gravity", q.gravity),
            ("coefficient", q.coefficient),
            ("exponent", q.exponent),
            ("step_length", q.step_length),
        ] {
            positive(n, key, v)?;
        }
        positive(
            n,
            "grain_density − fluid_density",
            q.grain_density - q.fluid_density,
        )?;
        let theta_c = match q.critical_shields {
            Some(t) => {
                positive(n, "critical_shields", t)?;
                t
            }
            None => soulsby_whitehouse_critical_shields(
                q.grain_diameter,
                q.grain_density,
                q.fluid_density,
                q.kinematic_viscosity,
                q.gravity,
            ),
        };
        let d = q.grain_diameter as f64;
        let s1 = q.grain_density as f64 / q.fluid_density as f64 - 1.0;
        let stress_scale = (q.grain_density - q.fluid_density) * q.gravity * q.grain_diameter;
        let flux_scale = (s1 * q.gravity as f64 * d * d * d).sqrt();
        let rate_scale =
            q.grain_density as f64 * flux_scale * q.coefficient as f64 / (q.step_length as f64 * d);
        Ok(MeyerPeterMueller {
            params,
            theta_c,
            stress_scale,
            rate_scale: rate_scale as f32,
        })
    }

    /// θc in force.
    pub fn critical_shields(&self) -> f32 {
        self.theta_c
    }

    /// The Shields number of shear stress `tau` (Pa).
    pub fn shields(&self, tau: f32) -> f32 {
        tau / self.stress_scale
    }

    /// The bed-load flux q (m²/s) under `tau`.
    pub fn flux(&self, tau: f32) -> f32 {
        let q = &self.params;
        self.rate(tau) * q.step_length * q.grain_diameter / q.grain_density
    }

    /// E (kg/(m²·s)) under shear stress `tau` (Pa).
    #[inline]
    pub fn rate(&self, tau: f32) -> f32 {
        let excess = self.shields(tau) - self.theta_c;
        if excess > 0.0 {
            self.rate_scale * excess.powf(self.params.exponent)
        } else {
            0.0
        }
    }
}

impl spherode_core::ErosionLaw for MeyerPeterMueller {
    fn name(&self) -> &str {
        "meyer_peter_mueller"
    }

    fn critical_stress(&self) -> f32 {
        self.theta_c * self.stress_scale
    }

    fn rates(&self, shear: &[f32], rate: &mut [f32]) {
        super::fill_rates(shear, rate, |tau| self.rate(tau));
    }

    fn wgsl(&self) -> Option<String> {
        let f = super::wgsl_f32;
        Some(format!(
            "fn erosion_rate(tau: f32) -> f32 {{\n    \
                 let excess = tau / {} - {};\n    \
                 if (excess > 0.0) {{ return {} * pow(excess, {}); }}\n    \
                 return 0.0;\n}}\n",
            f(self.stress_scale),
            f(self.theta_c),
            f(self.rate_scale),
            f(self.params.exponent),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::ErosionLaw;

    fn fine_sand() -> MeyerPeterMueller {
        MeyerPeterMueller::new(MeyerPeterMuellerParams::default()).unwrap()
    }

    #[test]
    fn the_flux_is_meyer_peter_muellers() {
        let law = fine_sand();
        // τc = θc (ρs − ρ) g d = 0.0477 · 1650 · 9.81 · 2e-4 = 0.154 Pa.
        assert!(
            (law.critical_stress() - 0.154).abs() < 0.002,
            "{}",
            law.critical_stress()
        );
        assert_eq!(law.rate(0.15), 0.0);
        // At θ = θc + 0.1: q = 8 · 0.1^1.5 · √(1.65 · 9.81 · 8e-12) = 2.88e-6 m²/s.
        let tau = (law.critical_shields() + 0.1) * 1650.0 * 9.81 * 0.2e-3;
        let q = law.flux(tau);
        assert!((q / 2.879e-6 - 1.0).abs() < 0.01, "{q}");
        let mut e = [0.0; 2];
        law.rates(&[0.0, tau], &mut e);
        assert_eq!(e[0], 0.0);
        assert!((e[1] - 2650.0 * q / 0.02).abs() < 1e-3 * e[1], "{e:?}");
    }

    #[test]
    fn a_grain_lighter_than_water_is_refused() {
        let mut p = fine_sand().params;
        p.grain_density = 900.0;
        let e = MeyerPeterMueller::new(p).unwrap_err().to_string();
        assert!(e.contains("grain_density"), "{e}");
    }
}
