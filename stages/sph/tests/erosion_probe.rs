mod erosion_common;
use erosion_common::*;
use spherode_core::{Phase, Solver};

#[test]
#[ignore]
fn probe_grains() {
    let p = channel("sediment_transport", "(critical_stress: 1e6, rest_time: 0.02)", 0.0, 0.08);
    let mut p = p;
    let nobed = std::env::var("NOBED").is_ok();
    if let Ok(a) = std::env::var("ALPHA") { p.sph.artificial_viscosity = a.parse().unwrap(); }
    if let Ok(a) = std::env::var("XSPH") { p.sph.xsph = a.parse().unwrap(); }
    if nobed { p.scene.solids.clear(); p.erosion = None; }
    let mut w = if nobed { spherode_sph::build_world(&p, &[]).unwrap() } else { spherode_sph::build_world(&p, &[bed_cloud()]).unwrap() };
    let mut reg = spherode_core::Registry::new();
    spherode_sph::register_builtin(&mut reg);
    let mut solver = spherode_sph::CpuSolver::new(&p, &reg, &w).unwrap();
    let grain = RHO_SOLID * SPACING.powi(3);
    let mut n = 0;
    for i in 0..w.particles.len() {
        let x = w.particles.position[i];
        if w.particles.phase[i] == Phase::Fluid && x.y < 0.06 && x.x > 0.04 && x.z > 0.02 && x.z < 0.06 && n < 0 {
            w.particles.phase[i] = Phase::Sediment; w.particles.mass[i] = grain; n += 1;
        }
    }
    for k in 0..400 {
        solver.step(&mut w).unwrap();
        if k % 40 == 0 {
            let pp = &w.particles;
            for i in 0..pp.len() {
                if pp.phase[i] == Phase::Sediment {
                    let dmin = (0..pp.len()).filter(|&j| pp.phase[j] == Phase::Solid).map(|j| (pp.position[j]-pp.position[i]).length()).fold(1.0f32, f32::min);
                    eprint!("[y {:.3} v {:.3} d {:.3} r {:.3}] ", pp.position[i].y, pp.velocity[i].length(), dmin, pp.sediment[i]);
                }
            }
            let vf = (0..pp.len()).filter(|&i| pp.phase[i] == Phase::Fluid).map(|i| pp.velocity[i].length()).fold(0.0f32, f32::max);
            let vs = (0..pp.len()).filter(|&i| pp.phase[i] == Phase::Fluid).map(|i| pp.velocity[i].length()).sum::<f32>() / pp.count(Phase::Fluid) as f32;
            eprintln!(" t={:.3} fluid max {vf:.3} mean {vs:.3}", w.time);
        }
    }
}
