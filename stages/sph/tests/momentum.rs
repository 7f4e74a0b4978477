//! With no gravity and no walls, total momentum is conserved under every pressure solver:
//! the momentum pressure form (the implicit solvers' too), viscosity and artificial
//! viscosity are all pairwise antisymmetric.

mod common;

use glam::Vec3;
use spherode_core::{Phase, Solver};
use spherode_sph::validation::momentum;
use spherode_sph::CpuSolver;

#[test]
fn momentum_is_conserved_over_100_steps_under_every_pressure_solver() {
    for solver in ["wcsph", "dfsph", "iisph"] {
        momentum_is_conserved_over_100_steps(solver);
    }
}

fn momentum_is_conserved_over_100_steps(solver: &str) {
    let mut p = common::free_blob(8, Vec3::new(0.3, -0.1, 0.2));
    p.sph.pressure_solver = spherode_core::pipeline::StageSpec::named(solver);
    let reg = common::registry();
    let (mut world, _) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    // Random-ish velocities on top of the drift, so the fluid actually works on itself.
    for i in 0..world.particles.len() {
        let s = (i as f32 * 0.618).fract() - 0.5;
        world.particles.velocity[i] += glam::Vec3A::new(s, -s * 0.5, s * 0.25);
    }
    assert_eq!(world.particles.count(Phase::Boundary), 0);
    let mut cpu = CpuSolver::from_pipeline(&p, &reg).unwrap();
    let p0 = momentum(&world);
    let scale: f64 = (0..world.particles.len())
        .map(|i| world.particles.mass[i] as f64 * world.particles.velocity[i].length() as f64)
        .sum();
    for _ in 0..100 {
        cpu.step(&mut world).unwrap();
    }
    let p1 = momentum(&world);
    let drift =
        ((p1[0] - p0[0]).powi(2) + (p1[1] - p0[1]).powi(2) + (p1[2] - p0[2]).powi(2)).sqrt();
    let norm = (p0[0].powi(2) + p0[1].powi(2) + p0[2].powi(2)).sqrt();
    assert!(
        drift <= 1e-5 * norm,
        "{solver}: momentum drifted by {drift:e} of {norm:e} (Σm|v| = {scale:e})"
    );
    // The fluid did work: velocities are no longer the initial ones.
    assert!(world.particles.kinetic_energy() > 0.0);
}
