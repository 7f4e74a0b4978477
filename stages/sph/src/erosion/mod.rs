//! Erosion models (stage kind `erosion`): the fluid wears the solid away, carries it and lays
//! it down again.
//!
//! # Contract with the solver
//! Each step the solver fills `particles.traction[b]` of every static particle with the force
//! the fluid exerts on it (the opposite of the Akinci boundary pressure and friction forces),
//! then calls [`ErosionModel::update`] with the step's CSR neighbourhoods (self included,
//! radius h). Solid particles come from `build_world` with `mass` = material density ·
//! spacing³ and `sediment` = erodible mass left (erodible fraction · mass).
//!
//! The models change phases in place; the particle count never changes. A detached particle
//! becomes `Sediment` with ψ = 0; a deposited grain becomes `Solid` with the poly6 ψ of its
//! static neighbours. A solver that derives ψ with another kernel should recompute the ψ of
//! static particles after a step whose [`ErosionStats`] report `detached` or `settled`.
//!
//! Per-phase meaning of `particles.sediment`: on `Solid`, erodible mass left (kg); on
//! `Fluid`, carried (suspended) sediment mass (kg, counted by `Particles::total_mass`); on
//! `Sediment`, the time (s) the grain has rested on the bed (not a mass).
//!
//! # Models
//! - [`ShearThreshold`] (`shear_threshold`): grain-by-grain detachment above τ_c.
//! - [`SedimentTransport`] (`sediment_transport`): adds suspension with a speed-dependent
//!   capacity, settling and deposition (Krištof et al. 2009).
//!
//! The parameters are in [`params`]; [`create_model`] builds the pipeline's model with the
//! scene's solid material filled in.
//!
//! # Parameters (RON `erosion: Some((model: (kind: ..., params: (...))))`)
//!
//! | key | default | meaning |
//! | --- | --- | --- |
//! | `critical_stress` | material's (8–10 Pa) | τ_c (Pa): below it nothing erodes |
//! | `erodibility` | material's | k (kg/(m²·s·Pa) = s/m): surfaces recede at k(τ − τ_c)/ρ_solid |
//! | `stress` | `"velocity"` | `"velocity"`: τ = μ·ū_t/d̄ + ρ0·C_f·ū_t² from the near-wall flow (zero in still water); `"traction"`: tangential solver traction per spacing² (also sees pressure drag and wall buoyancy) |
//! | `friction_coefficient` | `0.01` | C_f of the quadratic wall friction law |
//! | `suspended_fraction` | `0.5` | (transport) share of eroded mass carried off in the water; the rest leaves with the detached grain |
//! | `capacity` | `0.05` | (transport) K_c (s/m): water of mass m at speed v carries up to K_c·v·m of sediment |
//! | `settling_speed` | `0.05` | (transport) m/s at which sediment above capacity sinks and deposits |
//! | `deposition_speed` | `0.1` | (transport) grains slower than this (m/s) on the bed deposit |
//! | `rest_time` | `0.05` | (transport) seconds a grain must rest before it deposits |
//! | `contact_distance` | `1.5` | (transport) spacings within which a grain touches the bed |
//! | `deposit_on_walls` | `true` | (transport) grains may deposit on the tank floor too |
//!
//! Sediment density is the solid's `material.density` (its grains keep the solid particles'
//! mass, density·spacing³).

mod erode;
pub mod params;
mod scratch;
mod sediment_transport;
mod shear_threshold;
mod surface;
mod transport;

pub use erode::shear_field;
pub use params::{SedimentTransportParams, ShearThresholdParams, StressSource};
pub use sediment_transport::SedimentTransport;
pub use shear_threshold::ShearThreshold;

use spherode_core::pipeline::Material;
use spherode_core::registry::{parse_params, ErosionKind};
use spherode_core::{ErosionModel, Error, Pipeline, Registry, Result};

/// Registers the built-in erosion models.
pub fn register_builtin(reg: &mut Registry) {
    reg.builtin::<ErosionKind>(
        "shear_threshold",
        "solid particles under shear above τ_c lose erodible mass, then detach as sediment",
        |v| {
            let p = parse_params::<ShearThresholdParams>("erosion", "shear_threshold", v)?;
            Ok(Box::new(ShearThreshold::new(p)?))
        },
    );
    reg.builtin::<ErosionKind>(
        "sediment_transport",
        "erosion into suspended sediment with a speed-dependent capacity, settling and deposition (Krištof 2009)",
        |v| {
            let p = parse_params::<SedimentTransportParams>("erosion", "sediment_transport", v)?;
            Ok(Box::new(SedimentTransport::new(p)?))
        },
    );
}

/// Builds the pipeline's erosion model, or `None` when the pipeline has no `erosion`
/// section. The keys `critical_stress` and `erodibility` that the model's `params` leave out
/// are taken from the scene's solid material, so a pipeline states a material once, on its
/// solid. Solids with different such numbers are refused: particles do not record which
/// solid they came from, so one model cannot tell their materials apart.
pub fn create_model(reg: &Registry, p: &Pipeline) -> Result<Option<Box<dyn ErosionModel>>> {
    let Some(settings) = &p.erosion else {
        return Ok(None);
    };
    let params = with_material(&settings.model.params, scene_material(p)?)?;
    reg.create::<ErosionKind>(&settings.model.kind, &params)
        .map(Some)
}

/// The one material of the scene's solids (the default when there is no solid).
fn scene_material(p: &Pipeline) -> Result<Material> {
    let mut solids = p.scene.solids.iter().map(|s| s.material);
    let first = solids.next().unwrap_or_default();
    for (i, m) in solids.enumerate() {
        if m.critical_stress != first.critical_stress || m.erodibility != first.erodibility {
            return Err(Error::Invalid(format!(
                "scene.solids[{}] has critical_stress/erodibility ({}, {}) different from \
                 scene.solids[0] ({}, {}); one erosion model needs one material",
                i + 1,
                m.critical_stress,
                m.erodibility,
                first.critical_stress,
                first.erodibility
            )));
        }
    }
    Ok(first)
}

/// `params` with `critical_stress` and `erodibility` added from `m` where absent.
fn with_material(params: &ron::Value, m: Material) -> Result<ron::Value> {
    let mut map = match params {
        ron::Value::Unit => ron::Map::new(),
        ron::Value::Map(map) => map.clone(),
        other => {
            return Err(Error::Invalid(format!(
                "erosion.model.params must be a struct like (critical_stress: 5.0), got {other:?}"
            )))
        }
    };
    for (key, value) in [
        ("critical_stress", m.critical_stress),
        ("erodibility", m.erodibility),
    ] {
        let k = ron::Value::String(key.into());
        if map.get(&k).is_none() {
            map.insert(k, ron::Value::from(value));
        }
    }
    Ok(ron::Value::Map(map))
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::pipeline::{ErosionSettings, SolidSpec, StageSpec};

    fn pipeline(kind: &str, params: &str, materials: &[Material]) -> Pipeline {
        let mut p = Pipeline {
            erosion: Some(ErosionSettings {
                model: StageSpec {
                    kind: kind.into(),
                    params: ron::from_str(params).unwrap(),
                },
            }),
            ..Default::default()
        };
        for m in materials {
            p.scene.solids.push(SolidSpec {
                material: *m,
                ..Default::default()
            });
        }
        p
    }

    fn registry() -> Registry {
        let mut r = Registry::new();
        register_builtin(&mut r);
        r
    }

    #[test]
    fn the_scene_material_fills_what_params_leave_out() {
        let m = Material {
            critical_stress: 7.5,
            erodibility: 0.25,
            ..Default::default()
        };
        let merged = with_material(&ron::from_str("(erodibility: 1.0)").unwrap(), m).unwrap();
        let q: ShearThresholdParams = parse_params("erosion", "x", &merged).unwrap();
        assert_eq!((q.critical_stress, q.erodibility), (7.5, 1.0));
        let p = pipeline("sediment_transport", "(capacity: 0.5)", &[m]);
        let model = create_model(&registry(), &p).unwrap().unwrap();
        assert_eq!(model.name(), "sediment_transport");
    }

    #[test]
    fn two_materials_and_bad_params_are_refused() {
        let a = Material::default();
        let b = Material {
            critical_stress: a.critical_stress + 1.0,
            ..a
        };
        let p = pipeline("shear_threshold", "()", &[a, b]);
        let e = create_model(&registry(), &p).err().unwrap().to_string();
        assert!(e.contains("scene.solids[1]"), "{e}");
        let p = pipeline("shear_threshold", "(critical_stres: 1.0)", &[a]);
        assert!(create_model(&registry(), &p).is_err());
        let p = pipeline("sediment_transport", "(suspended_fraction: 2.0)", &[a]);
        let e = create_model(&registry(), &p).err().unwrap().to_string();
        assert!(e.contains("suspended_fraction"), "{e}");
        assert!(create_model(&registry(), &Pipeline::default())
            .unwrap()
            .is_none());
    }
}
