use super::{BoundaryKind, Pipeline};
use crate::error::{Error, Result};
use crate::registry::*;

/// Checks that every stage the pipeline names is registered (plugins loaded first).
pub fn validate_stages(p: &Pipeline, registry: &Registry) -> Result<()> {
    let sph = &p.sph;
    registry.check::<NeighborSearchKind>(&sph.neighbor_search.kind)?;
    registry.check::<EosKind>(&sph.eos.kind)?;
    registry.check::<IntegratorKind>(&sph.integrator.kind)?;
    for k in [
        &sph.kernels.density,
        &sph.kernels.pressure,
        &sph.kernels.viscosity,
        &sph.kernels.surface_tension,
    ] {
        registry.check::<KernelKind>(k.kind())?;
    }
    if let Some(s) = &p.sample {
        registry.check::<SamplerKind>(&s.sampler.kind)?;
    }
    if let Some(e) = &p.erosion {
        registry.check::<ErosionKind>(&e.model.kind)?;
        if let Some(law) = &e.law {
            registry.check::<ErosionLawKind>(&law.kind)?;
        }
    }
    if let Some(r) = &p.render {
        registry.check::<RendererKind>(&r.renderer.kind)?;
    }
    for e in &p.export.exporters {
        registry.check::<crate::registry::ExporterKind>(&e.kind)?;
    }
    Ok(())
}

/// The most wall layers `sph.boundary.layers` may ask for (a kernel reaches at most a few).
pub const MAX_BOUNDARY_LAYERS: u32 = 16;

/// Checks physical and logical sanity, so a run fails at once with a reason rather than
/// after minutes with garbage.
pub fn validate_physics(p: &Pipeline) -> Result<()> {
    let bad = |m: String| Err(Error::Invalid(m));
    let s = &p.scene;
    if !(s.spacing.is_finite() && s.spacing > 0.0) {
        return bad(format!(
            "scene.spacing must be positive and finite, got {}",
            s.spacing
        ));
    }
    if !(s.domain.min.is_finite() && s.domain.max.is_finite()) {
        return bad(format!(
            "scene.domain must be finite, got {:?}..{:?}",
            s.domain.min, s.domain.max
        ));
    }
    if s.domain.is_empty() || s.domain.volume() <= 0.0 {
        return bad("scene.domain is empty (min must be below max on every axis)".into());
    }
    if let Some(sample) = &p.sample {
        if sample.mesh.as_os_str().is_empty() {
            return bad("sample.mesh names no file".into());
        }
        if sample.count == 0 && sample.spacing.is_none() {
            return bad("sample: set count (surface samplers) or spacing (volume)".into());
        }
        if sample.spacing.is_some_and(|d| !(d.is_finite() && d > 0.0)) {
            return bad("sample.spacing must be positive".into());
        }
    } else if s.fluid.is_empty() && s.solids.is_empty() {
        return bad("the scene has no fluid block, no solid and no sample section".into());
    }
    for (i, b) in s.fluid.iter().enumerate() {
        if !(b.min.is_finite() && b.max.is_finite()) {
            return bad(format!("scene.fluid[{i}] must be finite"));
        }
        let block = crate::Aabb::new(b.min, b.max);
        if block.is_empty() {
            return bad(format!(
                "scene.fluid[{i}]: min must be below max on every axis"
            ));
        }
        if !s.domain.contains_box(&block) {
            return bad(format!(
                "scene.fluid[{i}] ({:?}..{:?}) is not inside the domain ({:?}..{:?})",
                b.min, b.max, s.domain.min, s.domain.max
            ));
        }
        if (b.max - b.min).min_element() < s.spacing {
            return bad(format!("scene.fluid[{i}] is thinner than one spacing"));
        }
    }
    for (i, solid) in s.solids.iter().enumerate() {
        if !(solid.scale.is_finite() && solid.scale > 0.0) {
            return bad(format!("scene.solids[{i}].scale must be positive"));
        }
        if solid.mesh.as_os_str().is_empty() {
            return bad(format!("scene.solids[{i}].mesh names no file"));
        }
    }
    let sph = &p.sph;
    if !(sph.rest_density.is_finite() && sph.rest_density > 0.0) {
        return bad("sph.rest_density must be positive".into());
    }
    if !(sph.support_ratio >= 1.0 && sph.support_ratio <= 5.0) {
        return bad(format!(
            "sph.support_ratio must lie in 1..5, got {}",
            sph.support_ratio
        ));
    }
    if sph.viscosity < 0.0 || sph.artificial_viscosity < 0.0 || sph.xsph < 0.0 {
        return bad("sph viscosity, artificial_viscosity and xsph must not be negative".into());
    }
    let ts = &sph.time_step;
    if !(ts.dt > 0.0 && ts.min_dt > 0.0 && ts.max_dt >= ts.min_dt && ts.cfl > 0.0) {
        return bad("sph.time_step: dt, min_dt, cfl must be positive and max_dt ≥ min_dt".into());
    }
    if sph.boundary.kind == BoundaryKind::Particles && sph.boundary.layers == 0 {
        return bad("sph.boundary.layers must be at least 1 for particle walls".into());
    }
    if sph.boundary.layers > MAX_BOUNDARY_LAYERS {
        return bad(format!(
            "sph.boundary.layers must be at most {MAX_BOUNDARY_LAYERS}, got {}",
            sph.boundary.layers
        ));
    }
    if !(0.0..=1.0).contains(&sph.neighbor_skin) {
        return bad(format!(
            "sph.neighbor_skin must be in [0, 1] (a fraction of h), got {}",
            sph.neighbor_skin
        ));
    }
    if !(sph.max_speed.is_finite() && sph.max_speed > 0.0) {
        return bad("sph.max_speed must be positive".into());
    }
    let r = &p.run;
    if !(r.duration.is_finite() && r.duration > 0.0) {
        return bad(format!(
            "run.duration must be positive and finite, got {}",
            r.duration
        ));
    }
    if !(r.fps.is_finite() && r.fps > 0.0) {
        return bad(format!(
            "run.fps must be positive and finite, got {}",
            r.fps
        ));
    }
    if let Some(render) = &p.render {
        if render.width == 0 || render.height == 0 {
            return bad("render.width and render.height must be positive".into());
        }
    }
    if p.export.every == 0 {
        return bad("export.every must be at least 1".into());
    }
    Ok(())
}
