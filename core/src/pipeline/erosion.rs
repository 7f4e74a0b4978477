use super::materials::{MaterialFields, MaterialSpec, MATERIAL_EXPECTED};
use super::StageSpec;
use serde::{Deserialize, Serialize};

/// Which erosion model runs, and by which law the bed wears.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ErosionSettings {
    /// The model (kind `erosion`): how eroded mass moves (`shear_threshold`: grains detach
    /// whole; `sediment_transport`: part is carried in suspension and settles).
    pub model: StageSpec,
    /// The erosion law (kind `erosion_law`): how fast a bed under shear stress τ loses mass.
    /// `None` takes the solid material's own (`partheniades` for cohesive materials,
    /// `meyer_peter_mueller` for sands).
    pub law: Option<StageSpec>,
}

impl Default for ErosionSettings {
    fn default() -> Self {
        ErosionSettings {
            model: StageSpec::named("shear_threshold"),
            law: None,
        }
    }
}

/// What a solid is made of: its grains, and how hard it is to wear away.
///
/// `density` sets the mass of the solid's particles (density·spacing³: the solid is packed
/// grains, pores ignored) and `erodible_fraction` their initial erodible mass, when the world
/// is built. `grain_diameter` and `density` decide how fast eroded grains settle (Ferguson &
/// Church 2004) and, for sands, the critical Shields stress (Soulsby & Whitehouse 1997).
/// `critical_stress` and `erosion_rate` are the cohesive (Partheniades) law's numbers.
///
/// In a pipeline a material is a preset name (`material: "fine_sand"`, see
/// [`super::materials::PRESETS`]), or a struct whose keys override a preset or, without
/// `preset`, the default `soft_demo`: `material: (preset: "silt", critical_stress: 0.3)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Material {
    /// Density of the grains and of the solid made of them, ρs (kg/m³).
    pub density: f32,
    /// Grain diameter d (m): settling speed and the Shields number.
    pub grain_diameter: f32,
    /// Critical shear stress τ_c (Pa) of the cohesive law: below it nothing erodes.
    pub critical_stress: f32,
    /// Erosion rate constant M of the cohesive law E = M (τ/τ_c − 1) (kg/(m²·s)).
    pub erosion_rate: f32,
    /// Cohesive (mud, clay: the Partheniades law) or not (sand: Shields and
    /// Meyer-Peter–Müller); picks the law when the pipeline names none.
    pub cohesive: bool,
    /// Fraction of each solid particle's mass that can erode (0..1].
    pub erodible_fraction: f32,
}

impl Default for Material {
    fn default() -> Self {
        super::materials::SOFT_DEMO
    }
}

impl<'de> Deserialize<'de> for Material {
    /// A preset name or a struct of overrides (see [`MaterialSpec`]).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error as _;
        let spec = match ron::Value::deserialize(d)? {
            ron::Value::String(name) => MaterialSpec::Preset(name),
            ron::Value::Unit => MaterialSpec::Fields(MaterialFields::default()),
            ron::Value::Map(map) => {
                MaterialSpec::Fields(MaterialFields::from_map(&map).map_err(D::Error::custom)?)
            }
            _ => return Err(D::Error::custom(MATERIAL_EXPECTED)),
        };
        spec.resolve().map_err(D::Error::custom)
    }
}
