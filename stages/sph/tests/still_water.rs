//! Water at rest in a small, shallow tank (the erosion channel's, without its solid) with no
//! damping at all (no artificial viscosity, no XSPH).
//!
//! With the cubic spline for density (the default) the motion left from the lattice start
//! stays bounded and gains no energy. With Müller's poly6 density and spiky pressure gradient
//! the same tank gains energy on its own (0.13 → 1.47 m/s mean speed, 2.27 → 8.95 J from
//! 0.1 s to 0.4 s; the same at a quarter of the time step, so not an integrator error): poly6
//! density and the spiky gradient are not the gradient of one density estimate, so the
//! pressure force need not conserve energy. Runs with that kernel set need damping.

mod erosion_common;

use erosion_common::*;
use spherode_core::{Phase, Solver, World};

fn mean_speed(w: &World) -> f32 {
    let p = &w.particles;
    let (s, n) = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .fold((0.0f32, 0usize), |(s, n), i| {
            (s + p.velocity[i].length(), n + 1)
        });
    s / n as f32
}

#[test]
fn undamped_still_water_with_a_consistent_density_kernel_does_not_speed_up() {
    let mut p = channel("shear_threshold", "()", 0.0, 0.08);
    p.erosion = None;
    p.scene.solids.clear();
    p.scene.fluid[0].min.y = 0.0;
    p.sph.artificial_viscosity = 0.0;
    p.sph.xsph = 0.0;
    p.sph.kernels.density = "cubic_spline".into();
    let mut reg = spherode_core::Registry::new();
    spherode_sph::register_builtin(&mut reg);
    let (mut w, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let energy = |w: &World| spherode_sph::validation::mechanical_energy(w, p.sph.gravity);
    let mut early = None;
    while w.time < 0.4 {
        solver.step(&mut w).unwrap();
        if early.is_none() && w.time >= 0.1 {
            early = Some((mean_speed(&w), energy(&w)));
        }
    }
    let ((v_early, e_early), v_late, e_late) = (early.unwrap(), mean_speed(&w), energy(&w));
    eprintln!(
        "mean speed {v_early} m/s at 0.1 s, {v_late} m/s at 0.4 s; energy {e_early:.6} J → {e_late:.6} J"
    );
    // The water left moving by the lattice start trades height, motion and compression as it
    // settles (the mean speed may rise, and kinetic plus potential energy swings by a few
    // 1e-3 as the compression's share comes and goes); what must not happen is energy from
    // nowhere. Measured: 0.07 → 0.10 m/s, 2.22495 → 2.22577 J; with poly6 density and the
    // spiky gradient 0.13 → 1.47 m/s and 2.27 → 8.95 J.
    assert!(v_late < 0.3, "{v_early} → {v_late} m/s");
    assert!(e_late <= e_early * 1.01, "energy {e_early} → {e_late} J");
}
