//! IISPH on Müller's kernels: with poly6 as the density kernel the relaxed Jacobi system is
//! poorly conditioned, and at ω = 0.5 alone the collapsing `bench_32k` block (here at 1/30 m
//! spacing, 20k particles with the walls) hit `max_iterations` and blew up at step 140. A
//! residual that grows halves ω for the rest of the solve; with that the run holds.

mod common;

use spherode_core::Solver;

#[test]
fn iisph_holds_a_collapsing_block_on_the_poly6_kernel() {
    let mut p = common::pipeline("bench_32k");
    assert_eq!(p.sph.kernels.density, "poly6".into());
    p.sph.pressure_solver.kind = "iisph".into();
    p.scene.spacing = 1.0 / 30.0;
    let reg = common::registry();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let mut vmax = 0.0f32;
    while world.time < 0.35 {
        let stats = solver
            .step(&mut world)
            .unwrap_or_else(|e| panic!("at t = {:.3} s: {e}", world.time));
        vmax = vmax.max(stats.max_speed);
    }
    println!("{} steps, max speed {vmax:.2} m/s", world.step);
    // Free fall from the block's top is 4 m/s; the splash against the far wall adds some.
    assert!(vmax < 15.0, "max speed {vmax} m/s");
}
