//! Named materials with numbers from the literature, so a pipeline can say
//! `material: "fine_sand"` instead of five numbers it would have to look up.
//!
//! Sands are non-cohesive: they follow the Shields criterion with θc from the
//! Soulsby–Whitehouse (1997) curve and Meyer-Peter–Müller (1948) transport; their
//! `critical_stress` below is θc (ρs − ρ) g d for water at 20 °C, for reference only (the law
//! computes it from d). Silt and clay are cohesive and follow Partheniades (1965); their τc
//! and M lie in the ranges Winterwerp & van Kesteren (2004, ch. 9) and Mitchener & Torfs
//! (1996) report for natural beds (τc 0.1–2 Pa, M 1e-5–5e-4 kg/(m²·s)).

use super::erosion::Material;

/// The demo's solid: not a natural material but a light (1600 kg/m³), very soft cohesive
/// solid of 2 mm grains that a 0.3 m dam-break wave visibly wears within a second
/// (E = M(τ/τc − 1) with τc = 5 Pa, M = 100 kg/(m²·s): surfaces recede at about 0.3 m/s
/// where the wall shear is 25 Pa above τc).
pub const SOFT_DEMO: Material = Material {
    density: 1600.0,
    grain_diameter: 2.0e-3,
    critical_stress: 5.0,
    erosion_rate: 100.0,
    cohesive: true,
    erodible_fraction: 1.0,
};

/// Every preset by name, as `material: "name"` selects it.
pub const PRESETS: &[(&str, Material)] = &[
    ("soft_demo", SOFT_DEMO),
    (
        // Quartz fine sand, d = 0.2 mm: D* = 5.1, θc = 0.048 (Soulsby–Whitehouse).
        "fine_sand",
        Material {
            density: 2650.0,
            grain_diameter: 0.2e-3,
            critical_stress: 0.154,
            erosion_rate: 0.0,
            cohesive: false,
            erodible_fraction: 1.0,
        },
    ),
    (
        // Quartz coarse sand, d = 1 mm: D* = 25, θc = 0.031.
        "coarse_sand",
        Material {
            density: 2650.0,
            grain_diameter: 1.0e-3,
            critical_stress: 0.51,
            erosion_rate: 0.0,
            cohesive: false,
            erodible_fraction: 1.0,
        },
    ),
    (
        // Silty mud, d50 = 30 µm.
        "silt",
        Material {
            density: 2650.0,
            grain_diameter: 30.0e-6,
            critical_stress: 0.2,
            erosion_rate: 2.0e-4,
            cohesive: true,
            erodible_fraction: 1.0,
        },
    ),
    (
        // Soft consolidated clay, settling as 4 µm particles.
        "soft_clay",
        Material {
            density: 2650.0,
            grain_diameter: 4.0e-6,
            critical_stress: 0.5,
            erosion_rate: 5.0e-5,
            cohesive: true,
            erodible_fraction: 1.0,
        },
    ),
];

/// The preset called `name`, or a message listing the presets.
pub fn preset(name: &str) -> Result<Material, String> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, m)| *m)
        .ok_or_else(|| {
            let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
            format!(
                "unknown material preset {name:?}; presets: {}",
                names.join(", ")
            )
        })
}

/// What a material key accepts, for the message when it gets something else.
pub const MATERIAL_EXPECTED: &str =
    "expected a quoted preset name (\"fine_sand\") or a struct like (preset: \"silt\", critical_stress: 0.3)";

/// A material as written in a pipeline: a preset name, or a struct of overrides.
#[derive(Debug, Clone)]
pub enum MaterialSpec {
    /// `material: "fine_sand"`.
    Preset(String),
    /// `material: (preset: "silt", critical_stress: 0.3)`; keys left out come from the
    /// preset (`soft_demo` without one).
    Fields(MaterialFields),
}

/// The keys of a material struct, each optional over its preset.
#[derive(Debug, Clone, Default)]
pub struct MaterialFields {
    /// The preset the other keys override (`soft_demo` when left out).
    pub preset: Option<String>,
    /// See [`Material::density`].
    pub density: Option<f32>,
    /// See [`Material::grain_diameter`].
    pub grain_diameter: Option<f32>,
    /// See [`Material::critical_stress`].
    pub critical_stress: Option<f32>,
    /// See [`Material::erosion_rate`].
    pub erosion_rate: Option<f32>,
    /// See [`Material::cohesive`].
    pub cohesive: Option<bool>,
    /// See [`Material::erodible_fraction`].
    pub erodible_fraction: Option<f32>,
}

/// The keys a material struct takes.
pub const MATERIAL_KEYS: &str =
    "preset, density, grain_diameter, critical_stress, erosion_rate, cohesive, erodible_fraction";

impl MaterialFields {
    /// Reads the keys of a RON struct, each a plain value (`critical_stress: 0.3`, not
    /// `Some(0.3)`); unknown keys are refused with the list of known ones.
    pub fn from_map(map: &ron::Map) -> Result<MaterialFields, String> {
        let mut f = MaterialFields::default();
        for (k, v) in map.iter() {
            let ron::Value::String(key) = k else {
                return Err(format!("material keys are names, got {k:?}"));
            };
            let number = || -> Result<f32, String> {
                v.clone()
                    .into_rust::<f32>()
                    .map_err(|e| format!("material.{key}: {e}"))
            };
            match key.as_str() {
                "preset" => {
                    f.preset = Some(
                        v.clone()
                            .into_rust::<String>()
                            .map_err(|e| format!("material.preset: {e}"))?,
                    )
                }
                "density" => f.density = Some(number()?),
                "grain_diameter" => f.grain_diameter = Some(number()?),
                "critical_stress" => f.critical_stress = Some(number()?),
                "erosion_rate" => f.erosion_rate = Some(number()?),
                "erodible_fraction" => f.erodible_fraction = Some(number()?),
                "cohesive" => {
                    f.cohesive = Some(
                        v.clone()
                            .into_rust::<bool>()
                            .map_err(|e| format!("material.cohesive: {e}"))?,
                    )
                }
                other => {
                    return Err(format!(
                        "unknown material key `{other}`; a material takes {MATERIAL_KEYS}"
                    ))
                }
            }
        }
        Ok(f)
    }
}

impl MaterialSpec {
    /// The material this spec names, checked: every number finite and in its range.
    pub fn resolve(self) -> Result<Material, String> {
        let m = match self {
            MaterialSpec::Preset(name) => preset(&name)?,
            MaterialSpec::Fields(f) => {
                let base = match &f.preset {
                    Some(name) => preset(name)?,
                    None => SOFT_DEMO,
                };
                Material {
                    density: f.density.unwrap_or(base.density),
                    grain_diameter: f.grain_diameter.unwrap_or(base.grain_diameter),
                    critical_stress: f.critical_stress.unwrap_or(base.critical_stress),
                    erosion_rate: f.erosion_rate.unwrap_or(base.erosion_rate),
                    cohesive: f.cohesive.unwrap_or(base.cohesive),
                    erodible_fraction: f.erodible_fraction.unwrap_or(base.erodible_fraction),
                }
            }
        };
        m.check()?;
        Ok(m)
    }
}

impl Material {
    /// Refuses numbers no material has, naming the key.
    pub fn check(&self) -> Result<(), String> {
        let positive = [
            ("density", self.density),
            ("grain_diameter", self.grain_diameter),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "material.{key} must be finite and positive, got {v}"
                ));
            }
        }
        for (key, v) in [
            ("critical_stress", self.critical_stress),
            ("erosion_rate", self.erosion_rate),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!(
                    "material.{key} must be finite and not negative, got {v}"
                ));
            }
        }
        if !(self.erodible_fraction >= 0.0 && self.erodible_fraction <= 1.0) {
            return Err(format!(
                "material.erodible_fraction must lie in [0, 1], got {}",
                self.erodible_fraction
            ));
        }
        if self.grain_diameter > 0.1 {
            return Err(format!(
                "material.grain_diameter is in metres: {} m is a boulder, not a grain",
                self.grain_diameter
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<Material, ron::error::SpannedError> {
        ron::from_str(s)
    }

    #[test]
    fn a_name_a_struct_and_overrides_resolve() {
        assert_eq!(
            parse("\"fine_sand\"").unwrap(),
            preset("fine_sand").unwrap()
        );
        let m = parse("(preset: \"silt\", critical_stress: 0.3)").unwrap();
        assert_eq!(m.critical_stress, 0.3);
        assert_eq!(m.grain_diameter, 30.0e-6);
        assert_eq!(parse("()").unwrap(), SOFT_DEMO);
        let back: Material = parse(&ron::to_string(&m).unwrap()).unwrap();
        assert_eq!(back, m);
    }

    #[test]
    fn unknown_presets_keys_and_nonsense_are_refused() {
        let e = parse("\"granite\"").unwrap_err().to_string();
        assert!(e.contains("granite") && e.contains("fine_sand"), "{e}");
        assert!(parse("(critical_stres: 1.0)").is_err());
        let e = parse("(grain_diameter: 2.0)").unwrap_err().to_string();
        assert!(e.contains("grain_diameter"), "{e}");
        let e = parse("(density: -1.0)").unwrap_err().to_string();
        assert!(e.contains("density"), "{e}");
    }
}
