//! Water at rest in a small, shallow tank with no damping at all (no artificial viscosity, no
//! XSPH): the regime `pipelines/hydrostatic.ron` (α = 0.2) does not cover.
//!
//! With the cubic spline for density the motion left from the lattice start (the summation
//! density of the lattice is not exactly ρ0) stays bounded: a few tenths of a m/s of sloshing
//! that only damping removes. With Müller's poly6 density and spiky pressure gradient (the
//! default kernel set) the same tank gains energy on its own (mean speed 0.25 → 0.94 m/s
//! from 0.1 s to 0.4 s, the water rising and thinning; the same at a quarter of the time
//! step, so not an integrator error). The likely reason is that poly6 density and the spiky
//! pressure gradient are not the gradient of one density estimate, so the pressure force need
//! not conserve energy; the cubic spline (also paired with spiky here) happens to stay
//! bounded. Runs with the default kernel set need damping
//! (α ≈ 0.05 or XSPH, as the erosion channel and `pipelines/spot_erosion.ron` use).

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
    let mut early = None;
    while w.time < 0.4 {
        solver.step(&mut w).unwrap();
        if early.is_none() && w.time >= 0.1 {
            early = Some(mean_speed(&w));
        }
    }
    let (early, late) = (early.unwrap(), mean_speed(&w));
    eprintln!("mean speed {early} m/s at 0.1 s, {late} m/s at 0.4 s");
    assert!(late < 0.3 && late < 1.3 * early, "{early} → {late} m/s");
}
