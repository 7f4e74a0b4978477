//! Every integrator honours the clamp walls: water in a clamp box stays near rest
//! (velocity Verlet once overwrote the velocities the walls had reflected, and a clamp box of
//! 200 particles reached 32 m/s).

mod common;

use glam::Vec3;
use spherode_core::pipeline::{BoundaryKind, FluidBlock, StageSpec};
use spherode_core::{Aabb, Pipeline, Solver};

fn clamp_box(integrator: &str) -> Pipeline {
    let mut p = Pipeline::default();
    p.scene.spacing = 0.01;
    p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::new(0.05, 0.12, 0.04));
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::ZERO,
        max: Vec3::new(0.05, 0.1, 0.04),
        ..Default::default()
    }];
    p.sph.boundary.kind = BoundaryKind::Clamp;
    // Clamp walls add no density: the column first sinks onto the floor. Settle that away,
    // so what is left to see is whether each integrator keeps the reflections.
    p.scene.settle = 0.3;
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
    // Clamp walls add no density, so fluid against them never quite rests (measured
    // 0.34–0.39 m/s for all three); what must hold is that no scheme pumps energy at the
    // walls: every scheme stays in the leapfrog's range.
    let leapfrog = speeds[1].1;
    for (integrator, vmax) in speeds {
        assert!(
            vmax < 0.5 && vmax < 1.5 * leapfrog,
            "{integrator}: {vmax} m/s"
        );
    }
}
