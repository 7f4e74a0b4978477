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
//! How fast an exposed particle loses erodible mass under shear stress τ is the erosion law's
//! (stage kind `erosion_law`, [`laws`]): `partheniades` for cohesive beds,
//! `meyer_peter_mueller` for sand, chosen by `erosion.law` or by the solid's material.
//!
//! The parameters are in [`params`]; [`create_model`] builds the pipeline's model and hands
//! it its law, with the scene's solid material filled in.
//!
//! # Parameters (RON `erosion: Some((model: (kind: ..., params: (...))))`)
//!
//! | key | default | meaning |
//! | --- | --- | --- |
//! | `stress` | `"velocity"` | `"velocity"`: τ = max(μ·ū_t/d̄, ρ0·C_f·ū_t²) from the near-wall flow (zero in still water); `"traction"`: tangential solver traction per spacing² (also sees pressure drag and wall buoyancy) |
//! | `friction_coefficient` | `0.01` | C_f of the quadratic wall friction law |
//! | `suspended_fraction` | `0.5` | (transport) share of eroded mass carried off in the water; the rest leaves with the detached grain |
//! | `capacity` | `0.05` | (transport) K_c (s/m): water of mass m at speed v carries up to K_c·v·m of sediment |
//! | `settling_speed` | Ferguson–Church w_s of the material | (transport) m/s at which sediment above capacity sinks and deposits |
//! | `deposition_speed` | `0.1` | (transport) grains slower than this (m/s) on the bed deposit |
//! | `rest_time` | `0.05` | (transport) seconds a grain must rest before it deposits |
//! | `contact_distance` | `1.5` | (transport) spacings within which a grain touches the bed |
//! | `deposit_on_walls` | `true` | (transport) grains may deposit on the tank floor too |
//!
//! A detached grain keeps the density of its material (`material.density`): it is a parcel
//! of grains of volume mass/density that the solver moves by gravity, buoyancy and drag
//! toward the water's velocity, calibrated so that in still water it sinks at the
//! Ferguson–Church speed of `material.grain_diameter` (see `crate::setup::GrainSettling`).

mod erode;
pub mod laws;
pub mod params;
mod scratch;
mod sediment_transport;
mod shear_threshold;
mod surface;
mod transport;

pub use erode::shear_field;
pub use params::{SedimentTransportParams, ShearThresholdParams, StressParams, StressSource};
pub use sediment_transport::SedimentTransport;
pub use shear_threshold::ShearThreshold;

use spherode_core::pipeline::Material;
use spherode_core::registry::{parse_params, ErosionKind};
use spherode_core::{ErosionModel, Error, Pipeline, Registry, Result};

/// Registers the built-in erosion models and laws.
pub fn register_builtin(reg: &mut Registry) {
    laws::register_builtin(reg);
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

/// Builds the pipeline's erosion model with its erosion law, or `None` when the pipeline has
/// no `erosion` section. `sediment_transport`'s `settling_speed`, when its params leave it
/// out, is the Ferguson–Church speed of the solid material's grains in the pipeline's fluid.
/// Solids of different materials are refused: particles do not record which solid they came
/// from, so one model cannot tell their materials apart.
pub fn create_model(reg: &Registry, p: &Pipeline) -> Result<Option<Box<dyn ErosionModel>>> {
    let Some(settings) = &p.erosion else {
        return Ok(None);
    };
    let material = scene_material(p)?;
    let fill = [("settling_speed", settling_speed(p, &material).into())];
    let params = if settings.model.kind == "sediment_transport" {
        laws::with_defaults(&settings.model.params, &fill)?
    } else {
        settings.model.params.clone()
    };
    let mut model = reg.create::<ErosionKind>(&settings.model.kind, &params)?;
    let law = laws::create_law(reg, p, &material)?;
    model.set_law(law.into());
    Ok(Some(model))
}

/// The Ferguson–Church settling speed (m/s) of `m`'s grains in the pipeline's fluid (its
/// kinematic viscosity is `sph.viscosity / sph.rest_density`).
pub fn settling_speed(p: &Pipeline, m: &Material) -> f32 {
    let sph = &p.sph;
    laws::ferguson_church(
        m.grain_diameter,
        m.density,
        sph.rest_density,
        sph.viscosity / sph.rest_density,
        sph.gravity.length(),
    )
}

/// The one material of the scene's solids (the default when there is no solid).
pub fn scene_material(p: &Pipeline) -> Result<Material> {
    let mut solids = p.scene.solids.iter().map(|s| s.material);
    let first = solids.next().unwrap_or_default();
    for (i, m) in solids.enumerate() {
        if m != first {
            return Err(Error::Invalid(format!(
                "scene.solids[{}] is of another material than scene.solids[0] ({m:?} against \
                 {first:?}); one erosion model needs one material",
                i + 1,
            )));
        }
    }
    Ok(first)
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::pipeline::{materials, ErosionSettings, SolidSpec, StageSpec};

    fn pipeline(kind: &str, params: &str, materials: &[Material]) -> Pipeline {
        let mut p = Pipeline {
            erosion: Some(ErosionSettings {
                model: StageSpec {
                    kind: kind.into(),
                    params: ron::from_str(params).unwrap(),
                },
                law: None,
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
    fn the_material_picks_the_law_and_the_settling_speed() {
        let sand = materials::preset("fine_sand").unwrap();
        let mut p = pipeline("sediment_transport", "(capacity: 0.5)", &[sand]);
        p.sph.viscosity = 1e-3;
        let law = laws::create_law(&registry(), &p, &sand).unwrap();
        assert_eq!(law.name(), "meyer_peter_mueller");
        // τc of 0.2 mm sand in water (ν = μ/ρ0 = 1e-6).
        assert!(
            (law.critical_stress() - 0.154).abs() < 0.01,
            "{}",
            law.critical_stress()
        );
        let clay = materials::preset("soft_clay").unwrap();
        let law = laws::create_law(
            &registry(),
            &pipeline("shear_threshold", "()", &[clay]),
            &clay,
        )
        .unwrap();
        assert_eq!((law.name(), law.critical_stress()), ("partheniades", 0.5));
        let model = create_model(&registry(), &p).unwrap().unwrap();
        assert_eq!(model.name(), "sediment_transport");
        assert!(settling_speed(&p, &sand) > settling_speed(&p, &clay));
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
        let p = pipeline("shear_threshold", "(friction_coeficient: 1.0)", &[a]);
        assert!(create_model(&registry(), &p).is_err());
        let p = pipeline("sediment_transport", "(suspended_fraction: 2.0)", &[a]);
        let e = create_model(&registry(), &p).err().unwrap().to_string();
        assert!(e.contains("suspended_fraction"), "{e}");
        let sand = materials::preset("fine_sand").unwrap();
        let mut p = pipeline("shear_threshold", "()", &[sand]);
        p.erosion.as_mut().unwrap().law = Some(StageSpec::named("partheniades"));
        let e = create_model(&registry(), &p).err().unwrap().to_string();
        assert!(e.contains("meyer_peter_mueller"), "{e}");
        assert!(create_model(&registry(), &Pipeline::default())
            .unwrap()
            .is_none());
    }
}
