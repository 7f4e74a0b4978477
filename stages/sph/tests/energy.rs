//! Energy: a pipeline that names only its scene and run (every solver setting at its default)
//! must never gain energy. A column of water collapses and sloshes in a closed box; its
//! kinetic plus potential energy may only fall (viscosity and wall friction dissipate).

mod common;

use spherode_core::pipeline::parse_pipeline;
use spherode_core::{Solver, World};
use std::path::Path;

const SLOSH: &str = r#"(
    name: "slosh",
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.2, 0.15, 0.04)),
        spacing: 0.005,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.08, 0.1, 0.04))],
    ),
    run: (duration: 0.6),
)"#;

fn energy(w: &World, g: glam::Vec3) -> f64 {
    spherode_sph::validation::mechanical_energy(w, g)
}

#[test]
fn sloshing_with_every_default_never_gains_energy() {
    let p = parse_pipeline(SLOSH, Path::new("slosh.ron")).unwrap();
    let reg = common::registry();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let g = p.sph.gravity;
    let e0 = energy(&world, g);
    let mut e_max = e0;
    let mut curve = Vec::new();
    while world.time < p.run.duration {
        solver.step(&mut world).unwrap();
        let e = energy(&world, g);
        e_max = e_max.max(e);
        if world.step % 200 == 0 {
            curve.push((world.time, e));
        }
    }
    for (t, e) in &curve {
        println!(
            "t = {t:.3} s: E = {e:.6} J ({:+.3} %)",
            100.0 * (e - e0) / e0
        );
    }
    println!(
        "start {e0:.6} J, highest {e_max:.6} J ({:+.4} %)",
        100.0 * (e_max - e0) / e0
    );
    assert!(
        e_max <= e0 * 1.005,
        "energy rose {:.3} %",
        100.0 * (e_max - e0) / e0
    );
    let moved = curve.iter().any(|&(_, e)| e < e0 * 0.99);
    assert!(moved, "the column collapsed and dissipated energy");
}
