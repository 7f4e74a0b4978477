//! The wgpu compute backend against the CPU solver on the same dam break: both read the same
//! pipeline and must agree within tolerance.

use spherode_core::pipeline::parse_pipeline;
use spherode_core::{Phase, Pipeline, Registry, Solver, World};
use spherode_gpu::sph::WgpuSolver;
use spherode_sph::{build_world, CpuSolver, SphSetup};
use std::path::Path;

const SCENE: &str = r#"(
    name: "gpu_vs_cpu",
    seed: 5,
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.3, 0.2, 0.04)),
        spacing: 0.008,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.08, 0.16, 0.04))],
    ),
    sph: (
        integrator: (kind: "symplectic_euler"),
        time_step: (adaptive: false, dt: 0.0001),
    ),
)"#;

fn registry() -> Registry {
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    reg
}

struct Summary {
    front: f32,
    com: glam::Vec3,
    mean_density: f32,
}

fn summarize(w: &World) -> Summary {
    let p = &w.particles;
    let fluid: Vec<usize> = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .collect();
    let front = fluid
        .iter()
        .map(|&i| p.position[i].x)
        .fold(f32::MIN, f32::max);
    let com = fluid
        .iter()
        .map(|&i| glam::Vec3::from(p.position[i]))
        .sum::<glam::Vec3>()
        / fluid.len() as f32;
    let mean_density = fluid.iter().map(|&i| p.density[i]).sum::<f32>() / fluid.len() as f32;
    Summary {
        front,
        com,
        mean_density,
    }
}

fn run(solver: &mut dyn Solver, world: &mut World, steps: usize) -> Summary {
    for _ in 0..steps {
        solver.step(world).expect("step");
    }
    solver.sync(world).expect("sync");
    summarize(world)
}

#[test]
fn wgpu_and_cpu_agree_on_a_dam_break() {
    let pipeline: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    let reg = registry();
    let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
    let start = build_world(&setup, &[]).unwrap();
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip(
        "wgpu_and_cpu_agree_on_a_dam_break",
        adapter.as_deref(),
    ) {
        return;
    }
    let mut gpu_world = start.clone();
    let mut gpu = WgpuSolver::new(setup, &gpu_world).expect("wgpu solver");
    eprintln!("wgpu solver on {}", gpu.adapter());
    let mut cpu_world = start.clone();
    let mut cpu = CpuSolver::from_pipeline(&pipeline, &reg).unwrap();
    let a = 0.08;
    // Early on the flow is smooth and the two must agree closely; later the free surface is
    // chaotic (tiny differences in summation order grow), so the check loosens.
    for (steps, front_tol, com_tol, rho_tol) in [(300, 0.03, 0.02, 0.01), (700, 0.1, 0.1, 0.05)] {
        let c = run(&mut cpu, &mut cpu_world, steps);
        let g = run(&mut gpu, &mut gpu_world, steps);
        assert!((gpu_world.time - cpu_world.time).abs() < 1e-9);
        eprintln!(
            "t = {:.3} s: front cpu {:.4} gpu {:.4}; com cpu {:?} gpu {:?}; density cpu {:.2} gpu {:.2}",
            cpu_world.time, c.front, g.front, c.com, g.com, c.mean_density, g.mean_density
        );
        assert!(
            (c.front - g.front).abs() < front_tol * c.front,
            "fronts differ: {} vs {}",
            c.front,
            g.front
        );
        assert!(
            (c.com - g.com).length() < com_tol * a,
            "centres of mass differ: {:?} vs {:?}",
            c.com,
            g.com
        );
        assert!((c.mean_density - g.mean_density).abs() < rho_tol * 1000.0);
    }
    // By 0.1 s the column has collapsed well past its width in both.
    let c = summarize(&cpu_world);
    assert!(c.front > 1.5 * a, "front {}", c.front);
}

#[test]
fn wgpu_refuses_what_it_does_not_simulate() {
    let mut pipeline: Pipeline = parse_pipeline(SCENE, Path::new("x.ron")).unwrap();
    pipeline.sph.surface_tension.coefficient = 0.07;
    let reg = registry();
    let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
    let world = build_world(&setup, &[]).unwrap();
    let err = WgpuSolver::new(setup, &world)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("sph.surface_tension.coefficient") && err.contains("cpu"),
        "{err}"
    );
}

/// Both backends take the speed of sound and the time-step rule from the one resolved
/// set-up, so they agree exactly (they once used 10·√(2gH) against 20 m/s, and λh/2/max(c, v)
/// against a fixed λh/c).
#[test]
fn cpu_and_wgpu_resolve_the_same_speed_of_sound_and_time_step_rule() {
    let pipeline: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    let mut pipeline = pipeline;
    pipeline.sph.time_step.adaptive = true;
    let reg = registry();
    let cpu = CpuSolver::from_pipeline(&pipeline, &reg).unwrap();
    let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
    let expected = 10.0 * spherode_sph::expected_top_speed(&pipeline);
    assert_eq!(setup.speed_of_sound, expected);
    assert_eq!(cpu.speed_of_sound(), expected);
    assert_eq!(cpu.time_step_rule(), &setup.time_step);
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip(
        "cpu_and_wgpu_resolve_the_same_speed_of_sound_and_time_step_rule",
        adapter.as_deref(),
    ) {
        return;
    }
    let world = build_world(&setup, &[]).unwrap();
    let rule = setup.time_step;
    let gpu = WgpuSolver::new(setup, &world).expect("wgpu solver");
    assert_eq!(gpu.time_step_rule(), &rule);
    assert_eq!(gpu.time_step_rule(), cpu.time_step_rule());
}
