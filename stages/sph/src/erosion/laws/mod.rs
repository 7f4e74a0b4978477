//! Erosion laws (stage kind `erosion_law`): how fast a bed under shear stress τ loses mass.
//!
//! - [`Partheniades`] (`partheniades`): cohesive beds (mud, clay), E = M (τ/τc − 1) for
//!   τ > τc (Partheniades 1965).
//! - [`MeyerPeterMueller`] (`meyer_peter_mueller`): non-cohesive beds (sand). The Shields
//!   number θ = τ / ((ρs − ρ) g d) against θc from the Soulsby–Whitehouse (1997) curve; above
//!   it the bed-load flux q = q* √((s − 1) g d³) with q* = 8 (θ − θc)^1.5 (Meyer-Peter &
//!   Müller 1948), picked up from the bed at E = ρs q / ℓ over a step length ℓ (Einstein
//!   1950: a grain hops about 100 d per step).
//!
//! The numbers of the bed come from the scene's solid material (`scene.solids[..].material`,
//! a preset name or a struct, see `spherode_core::pipeline::materials`) and the fluid's from
//! `sph`; [`create_law`] fills them into the law's params unless those set their own.

mod meyer_peter_mueller;
mod partheniades;
mod settling;

pub use meyer_peter_mueller::{MeyerPeterMueller, MeyerPeterMuellerParams};
pub use partheniades::{Partheniades, PartheniadesParams};
pub use settling::{ferguson_church, soulsby_whitehouse_critical_shields};

use spherode_core::pipeline::{Material, StageSpec};
use spherode_core::registry::{parse_params, ErosionLawKind};
use spherode_core::{ErosionLaw, Error, Pipeline, Registry, Result};

/// Registers the built-in erosion laws.
pub fn register_builtin(reg: &mut Registry) {
    reg.builtin::<ErosionLawKind>(
        "partheniades",
        "cohesive beds: E = M (τ/τc − 1) above τc (Partheniades 1965)",
        |v| {
            let p = parse_params::<PartheniadesParams>("erosion_law", "partheniades", v)?;
            Ok(Box::new(Partheniades::new(p)?))
        },
    );
    reg.builtin::<ErosionLawKind>(
        "meyer_peter_mueller",
        "sand: Shields θ against Soulsby–Whitehouse θc, q* = 8 (θ − θc)^1.5 (Meyer-Peter & Müller 1948)",
        |v| {
            let p =
                parse_params::<MeyerPeterMuellerParams>("erosion_law", "meyer_peter_mueller", v)?;
            Ok(Box::new(MeyerPeterMueller::new(p)?))
        },
    );
}

/// The law `p` names (or its material's own), with the material's and the fluid's numbers
/// filled into the params it leaves out.
pub fn create_law(
    reg: &Registry,
    p: &Pipeline,
    material: &Material,
) -> Result<Box<dyn ErosionLaw>> {
    let spec = match p.erosion.as_ref().and_then(|e| e.law.clone()) {
        Some(spec) => spec,
        None => StageSpec::named(if material.cohesive {
            "partheniades"
        } else {
            "meyer_peter_mueller"
        }),
    };
    let sph = &p.sph;
    let fill: Vec<(&str, ron::Value)> = match spec.kind.as_str() {
        "partheniades" => vec![
            ("critical_stress", material.critical_stress.into()),
            ("erosion_rate", material.erosion_rate.into()),
        ],
        "meyer_peter_mueller" => vec![
            ("grain_diameter", material.grain_diameter.into()),
            ("grain_density", material.density.into()),
            ("fluid_density", sph.rest_density.into()),
            (
                "kinematic_viscosity",
                (sph.viscosity / sph.rest_density).into(),
            ),
            ("gravity", sph.gravity.length().into()),
        ],
        _ => Vec::new(),
    };
    let params = with_defaults(&spec.params, &fill)?;
    reg.create::<ErosionLawKind>(&spec.kind, &params)
}

/// `params` with each of `fill` added where absent.
pub(crate) fn with_defaults(
    params: &ron::Value,
    fill: &[(&str, ron::Value)],
) -> Result<ron::Value> {
    let mut map = match params {
        ron::Value::Unit => ron::Map::new(),
        ron::Value::Map(map) => map.clone(),
        other => {
            return Err(Error::Invalid(format!(
                "erosion params must be a struct like (critical_stress: 5.0), got {other:?}"
            )))
        }
    };
    for (key, value) in fill {
        let k = ron::Value::String((*key).into());
        if map.get(&k).is_none() {
            map.insert(k, value.clone());
        }
    }
    Ok(ron::Value::Map(map))
}

/// Fills `rate` with `law(τ)` for every `shear` τ, on rayon: the batched loop every law's
/// `rates` is.
pub(crate) fn fill_rates(shear: &[f32], rate: &mut [f32], law: impl Fn(f32) -> f32 + Sync) {
    use rayon::prelude::*;
    rate.par_iter_mut()
        .zip(shear.par_iter())
        .with_min_len(1024)
        .for_each(|(e, &tau)| *e = law(tau));
}

/// `x` as a WGSL f32 literal that parses back to exactly `x` (the shortest decimal that
/// round-trips, with the `f` suffix so it is read as an f32, never rounded twice), so a law's
/// device copy computes with the very constants its host copy does.
pub fn wgsl_f32(x: f32) -> String {
    format!("{x:?}f")
}

/// Refuses a number that is not finite and positive, naming the law and key.
pub(crate) fn positive(law: &str, key: &str, v: f32) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::StageParams {
            kind: "erosion_law".into(),
            name: law.into(),
            message: format!("{key} must be finite and positive, got {v}"),
        })
    }
}

/// The law a model starts with until [`create_law`]'s is handed over: Partheniades with the
/// default material's numbers.
pub fn default_law() -> std::sync::Arc<dyn ErosionLaw> {
    std::sync::Arc::new(Partheniades {
        params: PartheniadesParams::default(),
    })
}
