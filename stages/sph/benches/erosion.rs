//! Criterion benchmark of the erosion update against a whole solver step, at the size of the
//! `spot_erosion` demo: ~13k water particles flowing at 1.5 m/s onto a ~2k-particle solid
//! block in a walled tank (spacing 0.0125 m). The budget is erosion ≤ 15 % of a step.

use criterion::{criterion_main, BatchSize, Criterion};
use spherode_core::pipeline::{ErosionSettings, FluidBlock, SolidSpec, StageSpec};
use spherode_core::registry::ErosionKind;
use spherode_core::{Aabb, ErosionContext, Pipeline, PointCloud, Registry, Solver, Vec3};

const SPACING: f32 = 0.0125;
const PARAMS: &str = "()";

fn pipeline() -> Pipeline {
    let mut p = Pipeline {
        seed: 3,
        ..Default::default()
    };
    p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::new(1.1, 0.4, 0.3));
    p.scene.spacing = SPACING;
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::ZERO,
        max: Vec3::new(0.3, 0.28, 0.3),
        velocity: Vec3::new(1.5, 0.0, 0.0),
        jitter: 0.05,
    }];
    p.scene.solids = vec![SolidSpec {
        mesh: "block.obj".into(),
        ..Default::default()
    }];
    p.sph.artificial_viscosity = 0.05;
    p.sph.xsph = 0.3;
    p.sph.boundary.layers = 1;
    p.erosion = Some(ErosionSettings {
        model: StageSpec {
            kind: "sediment_transport".into(),
            params: ron::from_str(PARAMS).unwrap(),
        },
        law: None,
    });
    p
}

/// A 0.2 × 0.15 × 0.15 m block of solid on the floor, in the wave's path.
fn block() -> PointCloud {
    let mut positions = Vec::new();
    for i in 0..16 {
        for j in 0..12 {
            for k in 0..12 {
                let x = Vec3::new(0.5, 0.0, 0.075)
                    + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * SPACING;
                positions.push(x);
            }
        }
    }
    let normals = vec![Vec3::ZERO; positions.len()];
    PointCloud {
        positions,
        normals,
        colors: None,
    }
}

fn erosion_vs_step(c: &mut Criterion) {
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    let p = pipeline();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[block()]).unwrap();
    // Let the water reach the block, so the update has exposed, loaded solid to work on.
    while world.time < 0.15 {
        solver.step(&mut world).unwrap();
    }
    let model = reg
        .create::<ErosionKind>("sediment_transport", &ron::from_str(PARAMS).unwrap())
        .unwrap();
    let ctx = ErosionContext {
        h: solver.h(),
        spacing: SPACING,
        rest_density: p.sph.rest_density,
        viscosity: p.sph.viscosity,
        gravity: p.sph.gravity,
    };
    let mut g = c.benchmark_group("erosion_demo_size");
    g.sample_size(20);
    let nbrs = solver.neighborhoods().clone();
    g.bench_function("erosion_update", |b| {
        b.iter_batched_ref(
            || world.clone(),
            |w| model.update(w, &nbrs, &ctx, 2e-4),
            BatchSize::LargeInput,
        )
    });
    g.bench_function("solver_step", |b| {
        b.iter(|| solver.step(&mut world).unwrap())
    });
    g.finish();
}

/// criterion's entry point; in a private module because `criterion_group!` makes a `pub fn`
/// that is no API of this bench.
mod harness {
    criterion::criterion_group!(benches, super::erosion_vs_step);
}
criterion_main!(harness::benches);
