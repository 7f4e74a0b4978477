//! `partheniades`: the cohesive-bed law E = M (τ/τc − 1) for τ > τc (Partheniades 1965).

use super::positive;
use serde::{Deserialize, Serialize};
use spherode_core::{ErosionLaw, Error, Result};

/// Parameters of `partheniades`; both default to the solid material's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PartheniadesParams {
    /// Critical shear stress for erosion τc (Pa).
    pub critical_stress: f32,
    /// Erosion rate constant M (kg/(m²·s)): the rate at τ = 2 τc.
    pub erosion_rate: f32,
}

impl Default for PartheniadesParams {
    /// The default material's (`soft_demo`).
    fn default() -> Self {
        let m = spherode_core::pipeline::materials::SOFT_DEMO;
        PartheniadesParams {
            critical_stress: m.critical_stress,
            erosion_rate: m.erosion_rate,
        }
    }
}

/// The `partheniades` law.
#[derive(Debug, Clone)]
pub struct Partheniades {
    pub(super) params: PartheniadesParams,
}

impl Partheniades {
    /// The law with these numbers; τc must be positive (the law divides by it), and so must
    /// M (a bed with M = 0 never erodes: a sand preset, which has none, wants
    /// `meyer_peter_mueller`).
    pub fn new(params: PartheniadesParams) -> Result<Self> {
        positive("partheniades", "critical_stress", params.critical_stress)?;
        if !(params.erosion_rate.is_finite() && params.erosion_rate > 0.0) {
            return Err(Error::StageParams {
                kind: "erosion_law".into(),
                name: "partheniades".into(),
                message: format!(
                    "erosion_rate must be finite and positive, got {} (a sand has none: use \
                     the law meyer_peter_mueller, or a cohesive material preset)",
                    params.erosion_rate
                ),
            });
        }
        Ok(Partheniades { params })
    }

    /// E (kg/(m²·s)) under shear stress `tau` (Pa).
    #[inline]
    pub fn rate(&self, tau: f32) -> f32 {
        let q = &self.params;
        (q.erosion_rate * (tau / q.critical_stress - 1.0)).max(0.0)
    }
}

impl ErosionLaw for Partheniades {
    fn name(&self) -> &str {
        "partheniades"
    }

    fn critical_stress(&self) -> f32 {
        self.params.critical_stress
    }

    fn rates(&self, shear: &[f32], rate: &mut [f32]) {
        super::fill_rates(shear, rate, |tau| self.rate(tau));
    }

    fn wgsl(&self) -> Option<String> {
        let (f, q) = (super::wgsl_f32, &self.params);
        Some(format!(
            "fn erosion_rate(tau: f32) -> f32 {{\n    \
                 return max({} * (tau / {} - 1.0), 0.0);\n}}\n",
            f(q.erosion_rate),
            f(q.critical_stress),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_below_the_threshold_and_linear_excess_above() {
        let law = Partheniades::new(PartheniadesParams {
            critical_stress: 0.5,
            erosion_rate: 5e-5,
        })
        .unwrap();
        let shear = [0.0, 0.4, 0.5, 1.0, 2.0];
        let mut e = [1.0; 5];
        law.rates(&shear, &mut e);
        assert_eq!(&e[..3], &[0.0, 0.0, 0.0]);
        assert!(
            (e[3] - 5e-5).abs() < 1e-9 && (e[4] - 15e-5).abs() < 1e-9,
            "{e:?}"
        );
        assert!(Partheniades::new(PartheniadesParams {
            critical_stress: 0.0,
            erosion_rate: 1.0
        })
        .is_err());
    }
}
