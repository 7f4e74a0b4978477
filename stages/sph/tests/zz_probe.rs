mod erosion_common;
use erosion_common::*;
use spherode_core::{Phase, Solver};

#[test]
fn probe() {
    let mut p = channel("sediment_transport", "(critical_stress: 1e6)", 0.0, 0.08);
    if std::env::var("NOX").is_ok() { p.sph.xsph = 0.0; }
    if std::env::var("NOA").is_ok() { p.sph.artificial_viscosity = 0.0; }
    let (mut w, mut solver) = solver_for(&p);
    let grain = RHO_SOLID * SPACING.powi(3);
    let mut n = 0;
    for i in 0..w.particles.len() {
        let x = w.particles.position[i];
        let lo = std::env::var("LO").map(|v| v.parse::<f32>().unwrap()).unwrap_or(0.1);
        if w.particles.phase[i] == Phase::Fluid && x.y > lo && x.y < lo + 0.02 && x.z > 0.02 && x.z < 0.06 && (x.x / 0.02).round() as i32 % 3 == 1 && n < 20 {
            w.particles.phase[i] = Phase::Sediment;
            w.particles.mass[i] = grain;
            n += 1;
        }
    }
    let mut next = 0.0;
    while w.time < 0.4 {
        solver.step(&mut w).unwrap();
        if w.time >= next {
            next += 0.05;
            let pp = &w.particles;
            let (mut y, mut vy, mut ay, mut rho, mut pr, mut k) = (0.0, 0.0, 0.0, 0.0, 0.0, 0);
            let (mut fv, mut fk) = (0.0, 0);
            for i in 0..pp.len() {
                if pp.mass[i] == grain && pp.phase[i] != Phase::Fluid {
                    y += pp.position[i].y; vy += pp.velocity[i].y; ay += pp.acceleration[i].y;
                    rho += pp.density[i]; pr += pp.pressure[i]; k += 1;
                } else if pp.phase[i] == Phase::Fluid { fv += pp.velocity[i].length(); fk += 1; }
            }
            let kf = k as f32;
            eprintln!("t {:.3} dt {:.2e} y {:.4} vy {:.4} ay {:.3} rho {:.1} p {:.1} fluid|v| {:.4} n {}", w.time, w.dt, y/kf, vy/kf, ay/kf, rho/kf, pr/kf, fv/fk as f32, k);
        }
    }
}
