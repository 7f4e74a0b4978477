use super::StageSpec;
use serde::{Deserialize, Serialize};

/// Which erosion model runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ErosionSettings {
    /// The model (kind `erosion`), e.g. `shear_threshold` or `sediment_transport`.
    pub model: StageSpec,
}

impl Default for ErosionSettings {
    fn default() -> Self {
        ErosionSettings {
            model: StageSpec::named("shear_threshold"),
        }
    }
}

/// What a solid is made of: how hard it is to wear away.
///
/// `density` sets the mass of the solid's particles (density·spacing³) and `erodible_fraction`
/// their initial erodible mass, when the world is built. `critical_stress` and `erodibility`
/// act during the run through the erosion model: the model's `params` take them from here
/// unless they set their own. The defaults make a soft, loose-sand-like solid that a dam-break
/// wave of a few tenths of a metre visibly wears within a second (surfaces recede at
/// k·(τ − τ_c)/density, about 0.3 m/s where the wall shear is 25 Pa above τ_c; the
/// `spot_erosion` demo loses ~7 % of Spot's mass in the first 0.4 s after impact).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Material {
    /// Critical shear stress τ_c (Pa) below which nothing erodes.
    pub critical_stress: f32,
    /// Erodibility k (kg/(m²·s·Pa)): mass lost per area and time per Pa above τ_c.
    pub erodibility: f32,
    /// Density of the solid and of its sediment (kg/m³).
    pub density: f32,
    /// Fraction of each solid particle's mass that can erode (0..1].
    pub erodible_fraction: f32,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            critical_stress: 5.0,
            erodibility: 20.0,
            density: 1600.0,
            erodible_fraction: 1.0,
        }
    }
}
