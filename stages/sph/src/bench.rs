//! The benchmark scene at any size: `pipelines/bench_32k.ron` (32³ fluid particles at
//! h = 1/20 m) with its fluid cube and tank scaled to N particles at the same spacing, so
//! cost per particle-step can be compared from 32k to 1M.

use glam::Vec3;
use spherode_core::pipeline::parse_pipeline;
use spherode_core::{Aabb, Pipeline, Result};
use std::path::Path;

/// The text of `pipelines/bench_32k.ron`, compiled in so benches run from any directory.
pub const BENCH_32K: &str = include_str!("../../../pipelines/bench_32k.ron");

/// `bench_32k` as shipped.
pub fn bench_32k() -> Result<Pipeline> {
    parse_pipeline(BENCH_32K, Path::new("pipelines/bench_32k.ron"))
}

/// `base` with its first fluid block made a cube of about `particles` lattice points and the
/// domain scaled by the same factor (the block keeps its place in the corner).
pub fn scaled(base: &Pipeline, particles: usize) -> Pipeline {
    let mut p = base.clone();
    let s = p.scene.spacing;
    let side = (particles as f64).cbrt().round().max(1.0) as f32;
    if let Some(b) = p.scene.fluid.first_mut() {
        let old = (b.max - b.min).max_element();
        let new = side * s;
        let k = new / old;
        let d = p.scene.domain;
        b.max = b.min + Vec3::splat(new);
        p.scene.domain = Aabb::new(d.min, d.min + (d.max - d.min) * k);
    }
    p.name = format!("{}_{}", base.name, particles);
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaling_keeps_the_spacing_and_hits_the_count() {
        let p = bench_32k().unwrap();
        let q = scaled(&p, 1_000_000);
        assert_eq!(q.scene.spacing, p.scene.spacing);
        let b = &q.scene.fluid[0];
        assert!(((b.max.x - b.min.x) / q.scene.spacing - 100.0).abs() < 1e-3);
        assert!(q.scene.domain.contains_box(&Aabb::new(b.min, b.max)));
    }
}
