//! Every integrator honours the clamp walls: water in a clamp box stays at rest (velocity
//! Verlet once overwrote the velocities the walls had reflected, and a clamp box of 200
//! particles reached 32 m/s).

mod common;

use glam::Vec3;
use spherode_core::pipeline::{BoundaryKind, FluidBlock, StageSpec};
use spherode_core::{Aabb, Pipeline, Solver};

fn clamp_box(integrator: &str) -> Pipeline {
    let mut p = Pipeline::default();
    p.scene.spacing = 0.01;
    p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::new(0.05, 0.12, 0.04));
    // A jittered block settled for a second: a cubic lattice is an equilibrium of SPH but an
    // unstable one (at rest, its undamped motion grows from 1e-4 to 0.1 m/s within 0.4 s
    // as the particles leave it), while the disordered packing the damped settle finds is a
    // stable one.
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::ZERO,
        max: Vec3::new(0.05, 0.1, 0.04),
        jitter: 0.1,
        ..Default::default()
    }];
    p.sph.boundary.kind = BoundaryKind::Clamp;
    p.scene.settle = 1.0;
    p.sph.integrator = StageSpec::named(integrator);
    p
}

#[test]
fn every_integrator_keeps_a_clamp_box_at_rest() {
    let reg = common::registry();
    let mut speeds = Vec::new();
    for integrator in ["symplectic_euler", "leapfrog", "velocity_verlet"] {
        let p = clamp_box(integrator);
        let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
        assert!(world.particles.len() >= 200);
        let mut vmax = 0.0f32;
        while world.time < 0.5 {
            vmax = vmax.max(solver.step(&mut world).unwrap().max_speed);
        }
        println!("{integrator}: max speed {vmax:.4} m/s");
        speeds.push((integrator, vmax));
    }
    // The clamp faces are mirrors (`solver/mirror.rs`), so the water beside them has its
    // full density and rests there.
    for (integrator, vmax) in speeds {
        assert!(vmax < 0.1, "{integrator}: {vmax} m/s");
    }
}
