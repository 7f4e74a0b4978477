//! A tank of water at rest (`pipelines/hydrostatic.ron`) settles to hydrostatic pressure:
//! the floor carries ρ g H (the pressure a gauge in the floor reads, from the fluid's force
//! on the floor particles), the pressure field inside grows as ρ g with depth, and the
//! velocities die away.

mod common;

use spherode_core::{Phase, Solver, World};

/// A pressure gauge in the middle of the floor: the downward force the fluid exerts on the
/// floor particles at least two spacings from the side walls, over their area (s² each).
fn floor_pressure(w: &World, lo: glam::Vec3, hi: glam::Vec3, s: f32) -> f64 {
    let p = &w.particles;
    let (mut f, mut n) = (0.0f64, 0usize);
    for i in 0..p.len() {
        let x = p.position[i];
        let inside = x.x > lo.x + 2.0 * s
            && x.x < hi.x - 2.0 * s
            && x.z > lo.z + 2.0 * s
            && x.z < hi.z - 2.0 * s;
        if p.phase[i] == Phase::Boundary && x.y < lo.y && inside {
            f -= p.traction[i].y as f64;
            n += 1;
        }
    }
    f / (n as f64 * (s * s) as f64)
}

/// Least-squares slope dp/dy of the interior fluid (away from walls and surface).
fn interior_slope(w: &World, lo: glam::Vec3, hi: glam::Vec3, s: f32, top: f32) -> f64 {
    let p = &w.particles;
    let (mut n, mut sy, mut sp, mut syy, mut syp) = (0.0f64, 0.0, 0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let x = p.position[i];
        let inside = x.x > lo.x + 2.0 * s
            && x.x < hi.x - 2.0 * s
            && x.z > lo.z + 2.0 * s
            && x.z < hi.z - 2.0 * s;
        if p.phase[i] == Phase::Fluid && inside && x.y > lo.y + 1.5 * s && x.y < top - 2.0 * s {
            let (y, pr) = (x.y as f64, p.pressure[i] as f64);
            n += 1.0;
            sy += y;
            sp += pr;
            syy += y * y;
            syp += y * pr;
        }
    }
    (n * syp - sy * sp) / (n * syy - sy * sy)
}

#[test]
fn tank_settles_to_hydrostatic_pressure() {
    let p = common::pipeline("hydrostatic");
    let reg = common::registry();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let (d, s) = (p.scene.domain, p.scene.spacing);
    let block = &p.scene.fluid[0];
    let height = (block.max.y - block.min.y) as f64;
    let g = p.sph.gravity.length() as f64;
    let rho_g_h = p.sph.rest_density as f64 * g * height;
    let (settle, until) = (0.4, 0.6);
    let (mut floor_sum, mut slope_sum, mut samples, mut vmax) = (0.0, 0.0, 0, 0.0f32);
    while world.time < until {
        let stats = solver.step(&mut world).unwrap();
        if world.time >= settle && world.step.checked_rem(10) == Some(0) {
            let top = spherode_sph::validation::surface_height(&world);
            floor_sum += floor_pressure(&world, d.min, d.max, s);
            slope_sum += interior_slope(&world, d.min, d.max, s, top);
            samples += 1;
            vmax = vmax.max(stats.max_speed);
        }
    }
    let floor = floor_sum / samples as f64;
    let slope = -slope_sum / samples as f64;
    println!("floor pressure {floor:.1} Pa vs ρgH {rho_g_h:.1} Pa; dp/dy {slope:.0} vs ρg {:.0}; vmax {vmax:.4} m/s", rho_g_h / height);
    assert!(
        (floor - rho_g_h).abs() <= 0.05 * rho_g_h,
        "floor pressure {floor} vs {rho_g_h}"
    );
    let rho_g = rho_g_h / height;
    assert!(
        (slope - rho_g).abs() <= 0.10 * rho_g,
        "pressure gradient {slope} vs {rho_g}"
    );
    let free_fall = (2.0 * g * height).sqrt() as f32;
    assert!(vmax < 0.04 * free_fall, "still moving: {vmax} m/s");
}
