//! Helpers shared by the integration tests: the registry, the repository's pipelines, and a
//! small random scene.

#![allow(dead_code)]

use glam::Vec3;
use spherode_core::pipeline::{load_pipeline, FluidBlock};
use spherode_core::{Aabb, Pipeline, Registry};
use std::path::PathBuf;

/// A registry with this crate's built-ins.
pub fn registry() -> Registry {
    let mut r = Registry::new();
    spherode_sph::register_builtin(&mut r);
    r
}

/// `pipelines/<name>.ron` from the repository root.
pub fn pipeline(name: &str) -> Pipeline {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../pipelines")
        .join(format!("{name}.ron"));
    load_pipeline(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// A jittered block of fluid moving through empty space: no gravity, no walls in reach.
pub fn free_blob(n_side: u32, velocity: Vec3) -> Pipeline {
    let mut p = Pipeline::default();
    let s = 0.01;
    let l = n_side as f32 * s;
    p.scene.spacing = s;
    p.scene.domain = Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0));
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::ZERO,
        max: Vec3::splat(l),
        velocity,
        jitter: 0.3,
    }];
    p.sph.gravity = Vec3::ZERO;
    p.sph.boundary.kind = spherode_core::pipeline::BoundaryKind::Clamp;
    p.sph.time_step.adaptive = false;
    p.sph.time_step.dt = 2e-4;
    p.sph.artificial_viscosity = 0.1;
    p.sph.viscosity = 0.01;
    p.sph.eos = spherode_core::pipeline::StageSpec {
        kind: "tait".into(),
        params: ron::from_str("(speed_of_sound: Some(10.0), clamp_negative: false)").unwrap(),
    };
    p.sph.reorder_every = 10;
    p
}
