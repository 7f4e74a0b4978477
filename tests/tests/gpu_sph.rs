//! The wgpu compute backend against the CPU solver on the same dam break: both read the same
//! pipeline and must agree within tolerance.

use spherode_core::pipeline::parse_pipeline;
use spherode_core::{Phase, Pipeline, Registry, Solver, World};
use spherode_gpu::sph::WgpuSolver;
use spherode_sph::{build_world, CpuSolver, SphSetup};
use std::path::Path;

const SCENE: &str = spherode_tests::SMALL_DAM;

fn registry() -> Registry {
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    reg
}

struct Summary {
    front: f32,
    com: glam::Vec3,
    mean_density: f32,
    /// Pressure-solver iterations (constant density, divergence) per step over the run.
    iterations: [f64; 2],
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
        iterations: [0.0; 2],
    }
}

fn run(solver: &mut dyn Solver, world: &mut World, steps: usize) -> Summary {
    let mut iterations = [0u64; 2];
    for _ in 0..steps {
        let s = solver.step(world).expect("step");
        iterations[0] += s.pressure_iterations as u64;
        iterations[1] += s.divergence_iterations as u64;
    }
    solver.sync(world).expect("sync");
    Summary {
        iterations: iterations.map(|k| k as f64 / steps as f64),
        ..summarize(world)
    }
}

/// Steps to run, then the tolerances on the front (relative), the centre of mass (of the
/// column's width) and the mean density (of ρ0) after them.
type Checkpoint = (usize, f32, f32, f32);

/// Early on the flow is smooth and the two must agree closely; later the free surface is
/// chaotic (tiny differences in summation order grow), so the check loosens.
const WCSPH_CHECKS: [Checkpoint; 2] = [(300, 0.03, 0.02, 0.01), (700, 0.1, 0.1, 0.05)];

/// Runs `pipeline` on both backends from the same world and holds them to the same dam
/// break: close early on, looser once the free surface turns chaotic.
fn backends_agree(test: &str, pipeline: &Pipeline, checks: &[Checkpoint]) -> Vec<[Summary; 2]> {
    let reg = registry();
    let setup = SphSetup::resolve(pipeline, &reg).unwrap();
    let start = build_world(&setup, &[]).unwrap();
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip(test, adapter.as_deref()) {
        return Vec::new();
    }
    let mut gpu_world = start.clone();
    let mut gpu = WgpuSolver::new(setup, &gpu_world).expect("wgpu solver");
    eprintln!("{test}: wgpu solver on {}", gpu.adapter());
    let mut cpu_world = start.clone();
    let mut cpu = CpuSolver::from_pipeline(pipeline, &reg).unwrap();
    let a = 0.08;
    let mut out = Vec::new();
    for &(steps, front_tol, com_tol, rho_tol) in checks {
        let c = run(&mut cpu, &mut cpu_world, steps);
        let g = run(&mut gpu, &mut gpu_world, steps);
        assert!((gpu_world.time - cpu_world.time).abs() < 1e-9);
        eprintln!(
            "{test}: t = {:.3} s: front cpu {:.4} gpu {:.4}; com cpu {:?} gpu {:?}; density cpu {:.2} gpu {:.2}",
            cpu_world.time, c.front, g.front, c.com, g.com, c.mean_density, g.mean_density
        );
        assert!(
            (c.front - g.front).abs() < front_tol * c.front,
            "{test}: fronts differ: {} vs {}",
            c.front,
            g.front
        );
        assert!(
            (c.com - g.com).length() < com_tol * a,
            "{test}: centres of mass differ: {:?} vs {:?}",
            c.com,
            g.com
        );
        assert!(
            (c.mean_density - g.mean_density).abs() < rho_tol * 1000.0,
            "{test}: mean densities differ: {} vs {}",
            c.mean_density,
            g.mean_density
        );
        out.push([c, g]);
    }
    // By 0.1 s the column has collapsed well past its width in both.
    let c = summarize(&cpu_world);
    if cpu_world.time > 0.099 {
        assert!(c.front > 1.5 * a, "{test}: front {}", c.front);
    }
    out
}

#[test]
fn wgpu_and_cpu_agree_on_a_dam_break() {
    let pipeline: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    backends_agree("dam break", &pipeline, &WCSPH_CHECKS);
}

/// DFSPH on the device: the same dam break at a 1 ms step (ten times the WCSPH one), both
/// solves iterating on the GPU as on the CPU, to the same flow and about as many iterations.
#[test]
fn wgpu_and_cpu_agree_on_a_dfsph_dam_break() {
    let mut pipeline: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    pipeline.sph.pressure_solver = spherode_core::pipeline::StageSpec::named("dfsph");
    pipeline.sph.time_step.dt = 0.001;
    let mut runs = backends_agree(
        "dfsph dam break",
        &pipeline,
        &[(30, 0.03, 0.02, 0.005), (70, 0.1, 0.1, 0.02)],
    );
    // At least 12 iterations a solve: more than the first step encodes, so it is undone
    // and run again with every round, and must still match the CPU.
    pipeline.sph.pressure_solver.params = ron::from_str("(min_iterations: 12)").unwrap();
    let again = backends_agree(
        "dfsph dam break, a step run again",
        &pipeline,
        &[(10, 0.03, 0.02, 0.005)],
    );
    if let Some([_, g]) = again.first() {
        assert!(g.iterations[0] >= 12.0, "{:?}", g.iterations);
    }
    runs.extend(again);
    for [c, g] in &runs {
        eprintln!(
            "dfsph iterations per step: density cpu {:.2} gpu {:.2}; divergence cpu {:.2} gpu {:.2}",
            c.iterations[0], g.iterations[0], c.iterations[1], g.iterations[1]
        );
        for k in 0..2 {
            assert!(g.iterations[k] >= 1.0, "the GPU's solve {k} never iterated");
            assert!(
                (c.iterations[k] - g.iterations[k]).abs() <= 0.25 * c.iterations[k] + 1.0,
                "solve {k}: cpu {} gpu {} iterations per step",
                c.iterations[k],
                g.iterations[k]
            );
        }
    }
}

/// IISPH on the device: the same dam break at a 1 ms step, its projected Jacobi iterating on
/// the GPU as on the CPU (no divergence solve), to the same flow and about as many
/// iterations.
#[test]
fn wgpu_and_cpu_agree_on_an_iisph_dam_break() {
    let mut pipeline: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    pipeline.sph.pressure_solver = spherode_core::pipeline::StageSpec::named("iisph");
    pipeline.sph.time_step.dt = 0.001;
    let runs = backends_agree(
        "iisph dam break",
        &pipeline,
        &[(30, 0.03, 0.02, 0.005), (70, 0.1, 0.1, 0.02)],
    );
    for [c, g] in &runs {
        eprintln!(
            "iisph iterations per step: cpu {:.2} gpu {:.2}",
            c.iterations[0], g.iterations[0]
        );
        assert!(g.iterations[0] >= 2.0, "the GPU's solve never iterated");
        assert_eq!(g.iterations[1], 0.0, "IISPH has no divergence solve");
        assert!(
            (c.iterations[0] - g.iterations[0]).abs() <= 0.25 * c.iterations[0] + 1.0,
            "cpu {} gpu {} iterations per step",
            c.iterations[0],
            g.iterations[0]
        );
    }
}

/// The settled tank under IISPH on the device stays at rest: the run's first step is the
/// pipeline's 0.1 ms and its second the implicit 2 ms, and the first step's stiffness, which
/// carries a push that went as 1/dt², must not warm-start the second (the solve starts cold
/// after the step changed more than 2×, as on the CPU).
#[test]
fn the_settled_tank_stays_at_rest_under_iisph_on_the_gpu() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("iisph tank", adapter.as_deref()) {
        return;
    }
    let path = spherode_tests::root_file("pipelines/hydrostatic.ron");
    let mut p = spherode_core::pipeline::load_pipeline(&path).unwrap();
    p.sph.artificial_viscosity = 0.0;
    p.sph.xsph = 0.0;
    p.sph.pressure_solver = spherode_core::pipeline::StageSpec::named("iisph");
    let reg = registry();
    let setup = SphSetup::resolve(&p, &reg).unwrap();
    let mut world = build_world(&setup, &[]).unwrap();
    spherode_sph::settle(&p, &reg, &mut world).unwrap();
    let mut gpu = WgpuSolver::new(setup, &world).unwrap();
    let mut fastest = 0.0f32;
    while world.time < 0.1 {
        fastest = fastest.max(gpu.step(&mut world).unwrap().max_speed);
    }
    eprintln!("iisph tank on the GPU: max speed {fastest:.4} m/s over 0.1 s");
    assert!(fastest < 0.15, "moving at {fastest} m/s");
}

/// Warm start on the device saves iterations as on the CPU: the same dam break with a tight
/// density bound, with and without it.
#[test]
fn the_gpu_needs_fewer_dfsph_iterations_with_warm_start() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("dfsph warm start", adapter.as_deref()) {
        return;
    }
    let reg = registry();
    let mut per_step = Vec::new();
    for (warm, divergence) in [(true, true), (false, true), (true, false)] {
        let mut p: Pipeline = parse_pipeline(SCENE, Path::new("warm.ron")).unwrap();
        p.sph.pressure_solver = spherode_core::pipeline::StageSpec {
            kind: "dfsph".into(),
            params: ron::from_str(&format!(
                "(max_density_error: 0.00005, min_iterations: 1, warm_start: {warm}, \
                 divergence_solver: {divergence})"
            ))
            .unwrap(),
        };
        p.sph.time_step.dt = 0.001;
        let setup = SphSetup::resolve(&p, &reg).unwrap();
        let mut world = build_world(&setup, &[]).unwrap();
        let mut gpu = WgpuSolver::new(setup, &world).unwrap();
        let s = run(&mut gpu, &mut world, 40);
        eprintln!(
            "warm start {warm}, divergence solve {divergence}: {:.2} constant-density and {:.2} \
             divergence iterations per step, {} of 40 steps run again",
            s.iterations[0],
            s.iterations[1],
            gpu.redone_steps()
        );
        // The rounds a step encodes follow the last step's count: running out is rare.
        assert!(
            gpu.redone_steps() <= 4,
            "{} steps redone",
            gpu.redone_steps()
        );
        per_step.push(s.iterations[0]);
    }
    assert!(per_step[0] < per_step[1], "{per_step:?}");
}

/// What the shipped pipelines use beyond the core: artificial viscosity and XSPH with the
/// leapfrog (`bench_32k`), velocity Verlet, the clamp walls, surface tension; each must move
/// the water as the CPU does.
#[test]
fn wgpu_and_cpu_agree_with_artificial_viscosity_xsph_every_integrator_clamp_walls_and_tension() {
    let base: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    let mut leapfrog = base.clone();
    leapfrog.sph.integrator = spherode_core::pipeline::StageSpec::named("leapfrog");
    leapfrog.sph.artificial_viscosity = 0.05;
    leapfrog.sph.xsph = 0.5;
    backends_agree("leapfrog + AV + XSPH", &leapfrog, &WCSPH_CHECKS);
    let mut verlet = base.clone();
    verlet.sph.integrator = spherode_core::pipeline::StageSpec::named("velocity_verlet");
    verlet.sph.boundary.kind = spherode_core::pipeline::BoundaryKind::Clamp;
    backends_agree("velocity Verlet + clamp walls", &verlet, &WCSPH_CHECKS);
    let mut tension = base.clone();
    tension.sph.surface_tension.coefficient = 0.0728;
    backends_agree("surface tension", &tension, &WCSPH_CHECKS);
}

/// The CPU's clamp-box test (`stages/sph/tests/integrator_walls.rs`) on the GPU: water held
/// by clamp walls alone (mirrors, as on the CPU), a jittered block settled for a second
/// first, under each integrator: it stays at rest (below 0.1 m/s over 0.5 s).
#[test]
fn a_clamp_box_stays_at_rest_on_the_gpu_under_every_integrator() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("clamp box", adapter.as_deref()) {
        return;
    }
    let reg = registry();
    let mut speeds = Vec::new();
    for integrator in ["symplectic_euler", "leapfrog", "velocity_verlet"] {
        let mut p = Pipeline::default();
        p.scene.spacing = 0.01;
        p.scene.domain =
            spherode_core::Aabb::new(glam::Vec3::ZERO, glam::Vec3::new(0.05, 0.12, 0.04));
        p.scene.fluid = vec![spherode_core::pipeline::FluidBlock {
            min: glam::Vec3::ZERO,
            max: glam::Vec3::new(0.05, 0.1, 0.04),
            jitter: 0.1,
            ..Default::default()
        }];
        p.sph.boundary.kind = spherode_core::pipeline::BoundaryKind::Clamp;
        p.scene.settle = 1.0;
        p.sph.integrator = spherode_core::pipeline::StageSpec::named(integrator);
        let setup = SphSetup::resolve(&p, &reg).unwrap();
        let mut world = build_world(&setup, &[]).unwrap();
        spherode_sph::settle(&p, &reg, &mut world).unwrap();
        world.time = 0.0;
        let mut gpu = WgpuSolver::new(setup, &world).expect("wgpu solver");
        let mut vmax = 0.0f32;
        while world.time < 0.5 {
            vmax = vmax.max(gpu.step(&mut world).expect("step").max_speed);
        }
        eprintln!("clamp box on the GPU, {integrator}: max speed {vmax:.4} m/s");
        speeds.push((integrator, vmax));
    }
    for (integrator, vmax) in speeds {
        assert!(vmax < 0.1, "{integrator}: {vmax} m/s");
    }
}

#[test]
fn wgpu_refuses_what_it_does_not_simulate() {
    let mut pipeline: Pipeline = parse_pipeline(SCENE, Path::new("x.ron")).unwrap();
    pipeline.sph.neighbor_search = spherode_core::pipeline::StageSpec::named("hash_grid");
    let reg = registry();
    let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
    let world = build_world(&setup, &[]).unwrap();
    let err = WgpuSolver::new(setup, &world)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("sph.neighbor_search") && err.contains("cpu"),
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

/// The same seed gives the same bits on the same adapter: the grid's cells are ordered by
/// particle index, so every sum runs in one order whatever order the threads ran.
#[test]
fn a_wgpu_run_is_the_same_bits_every_time() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("wgpu determinism", adapter.as_deref()) {
        return;
    }
    let mut pipeline: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    pipeline.sph.artificial_viscosity = 0.05;
    pipeline.sph.xsph = 0.5;
    let reg = registry();
    let run_once = || {
        let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
        let mut world = build_world(&setup, &[]).unwrap();
        let mut gpu = WgpuSolver::new(setup, &world).expect("wgpu solver");
        for _ in 0..300 {
            gpu.step(&mut world).expect("step");
        }
        gpu.sync(&mut world).expect("sync");
        world.particles
    };
    let (a, b) = (run_once(), run_once());
    let bits = |p: &spherode_core::Particles| -> Vec<u32> {
        p.position
            .iter()
            .chain(&p.velocity)
            .flat_map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
            .chain(p.density.iter().map(|d| d.to_bits()))
            .collect()
    };
    assert!(
        a.position
            != build_world(&SphSetup::resolve(&pipeline, &reg).unwrap(), &[])
                .unwrap()
                .particles
                .position
    );
    assert_eq!(bits(&a), bits(&b), "two runs of one pipeline differ");
}

/// Every step reports what the device measured (the fastest speed, the density error) and
/// takes its next dt from it, as the CPU does; a particle past `sph.max_speed` stops the run
/// at that step, naming it.
#[test]
fn each_wgpu_step_measures_itself_and_a_blow_up_stops_at_its_step() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("wgpu step figures", adapter.as_deref()) {
        return;
    }
    let mut pipeline: Pipeline = parse_pipeline(SCENE, Path::new("gpu_vs_cpu.ron")).unwrap();
    pipeline.sph.time_step.adaptive = true;
    let reg = registry();
    let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
    let mut world = build_world(&setup, &[]).unwrap();
    let limit = setup.guard.max_speed;
    let mut gpu = WgpuSolver::new(setup, &world).expect("wgpu solver");
    let mut dts = Vec::new();
    let mut last = None;
    for _ in 0..200 {
        let s = gpu.step(&mut world).expect("step");
        dts.push(s.dt);
        last = Some(s);
    }
    let s = last.expect("steps ran");
    gpu.sync(&mut world).expect("sync");
    let host_max = world.particles.max_speed();
    assert!(
        (s.max_speed - host_max).abs() <= 1e-4 * host_max.max(1e-3),
        "the device's fastest speed {} against the host's {host_max}",
        s.max_speed
    );
    assert!(s.max_speed > 0.05, "the column is falling: {}", s.max_speed);
    assert!(
        s.density_error > 0.0 && s.density_error < 0.2,
        "{}",
        s.density_error
    );
    assert!(
        dts.windows(2).any(|w| w[0] != w[1]),
        "the adaptive step never changed: {:?}",
        &dts[..5]
    );
    // Phases timed apart by timestamp queries where the device has them.
    let t = s.times;
    let stamped = spherode_gpu::context().expect("adapter").has_timestamps();
    eprintln!("timestamp queries: {stamped}; phase times (ms): {t:?}");
    if stamped {
        assert!(
            t.neighbors > 0.0 && t.density > 0.0 && t.forces > 0.0 && t.integrate > 0.0,
            "{t:?}"
        );
    } else {
        assert!(t.integrate > 0.0 && t.neighbors == 0.0, "{t:?}");
    }

    // A particle thrown past the guard's limit: the very next step stops, naming it.
    let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
    let mut world = build_world(&setup, &[]).unwrap();
    let k = (0..world.particles.len())
        .find(|&i| world.particles.phase[i] == Phase::Fluid)
        .expect("fluid");
    world.particles.velocity[k].x = 10.0 * limit;
    let mut gpu = WgpuSolver::new(setup, &world).expect("wgpu solver");
    match gpu.step(&mut world) {
        Err(spherode_core::Error::BlowUp { step, particle, .. }) => {
            assert_eq!((step, particle), (1, k));
        }
        other => panic!("expected a blow-up at step 1, particle {k}: {other:?}"),
    }
}

/// A scene whose fluid alone is past the device's buffer limits is refused before its world
/// is built, naming the limit and how many particles fit.
#[test]
fn a_scene_too_large_for_the_device_is_refused_before_it_is_built() {
    let Ok(ctx) = spherode_gpu::context() else {
        spherode_tests::gpu_available_or_skip("device limits", Some("no adapter"));
        return;
    };
    let limits = ctx.device.limits();
    let fit = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
        / 16;
    if fit > 20_000_000 {
        eprintln!(
            "skipping: this device holds {fit} particles, too many to build a scene past it here"
        );
        return;
    }
    let mut p: Pipeline = parse_pipeline(SCENE, Path::new("too_large.ron")).unwrap();
    p.sph.backend = spherode_core::pipeline::Backend::Wgpu;
    // A fluid block of 1.1 × fit particles.
    let side = ((fit as f64 * 1.1).cbrt().ceil() as f32) * p.scene.spacing;
    p.scene.domain.max = glam::Vec3::splat(side * 1.2);
    p.scene.fluid[0].max = glam::Vec3::splat(side);
    let reg = spherode_run::builtin_registry();
    let err = spherode_run::Simulation::without_outputs(p, &reg)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("max_storage_buffer_binding_size")
            && err.contains(&format!("at most {fit} particles fit")),
        "{err}"
    );
}
