//! The Martin & Moyce (1952) dam break (`pipelines/dam_break.ron`): the surge front
//! Z = x/a against T = t·√(2g/a) stays within 10 % of the measured front up to T = 3.

mod common;

use spherode_core::Solver;
use spherode_sph::{build_world, front_position, CpuSolver};

const DATA: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/martin_moyce_1952.csv"
));

/// The (T, Z) points of the a = 2.25 in series up to `t_max`.
fn measured(t_max: f64) -> Vec<(f64, f64)> {
    DATA.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("series"))
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f.len() == 3 && f[0] == "a_2.25in")
                .then(|| (f[1].parse().unwrap(), f[2].parse().unwrap()))
        })
        .filter(|&(t, _)| t <= t_max)
        .collect()
}

#[test]
fn front_follows_martin_moyce_up_to_t3() {
    let mut p = common::pipeline("dam_break");
    // Only the run's length and the far end of the tank, which the front does not reach by
    // T = 3, are cut for speed; the physics is the pipeline's.
    p.scene.domain.max.x = 0.24;
    let a = p.scene.fluid[0].max.x as f64;
    assert!((a - 0.05715).abs() < 1e-6);
    let g = p.sph.gravity.length() as f64;
    let t_scale = (2.0 * g / a).sqrt();
    let data = measured(3.0);
    assert!(data.len() >= 4);
    let reg = common::registry();
    let mut world = build_world(&p, &[]).unwrap();
    let mut solver = CpuSolver::new(&p, &reg, &world).unwrap();
    let mut track = vec![(0.0f64, front_position(&world) as f64 / a)];
    let t_end = data.last().unwrap().0 / t_scale + 0.01;
    while world.time < t_end {
        solver.step(&mut world).unwrap();
        track.push((world.time * t_scale, front_position(&world) as f64 / a));
    }
    let z_at = |t: f64| {
        let k = track
            .partition_point(|&(tt, _)| tt < t)
            .clamp(1, track.len() - 1);
        let ((t0, z0), (t1, z1)) = (track[k - 1], track[k]);
        z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    };
    let mut worst: f64 = 0.0;
    for &(t, z) in &data {
        let sim = z_at(t);
        let err = (sim - z) / z;
        println!(
            "T = {t:.3}: Z measured {z:.3}, simulated {sim:.3} ({:+.1} %)",
            100.0 * err
        );
        worst = worst.max(err.abs());
    }
    assert!(worst <= 0.10, "worst front error {:.1} %", 100.0 * worst);
}
