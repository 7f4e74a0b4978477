//! End-to-end tests of the ABI 2 stage kinds: the example plugins (integrators, equation of
//! state, pressure solver, erosion model, exporter, renderer) are built as real cdylibs,
//! loaded through the host and run through pipelines; the testkit's misbehaving stages are
//! refused with errors naming the plugin and the stage.

use glam::{Vec3, Vec3A};
use spherode_core::plugin_host::load_plugin;
use spherode_core::registry::{ExporterKind, RendererKind};
use spherode_core::{Error, Phase, Pipeline, Registry, Solver, World};
use spherode_tests::plugin_libs;
use std::path::{Path, PathBuf};

/// Every plugin crate these tests load, built in one cargo call.
const CRATES: [&str; 9] = [
    "spherode-plugin-stepper",
    "spherode-plugin-blobs",
    "spherode-plugin-cole",
    "spherode-plugin-iisph",
    "spherode-plugin-abrasion",
    "spherode-plugin-csv",
    "spherode-plugin-depthmap",
    "spherode-testplugin-kit",
    "spherode-testplugin-old-abi",
];

fn lib(package: &str) -> PathBuf {
    plugin_libs::build(&CRATES);
    plugin_libs::lib(package)
}

/// The built-in registry with the plugins `packages` loaded.
fn registry(packages: &[&str]) -> Registry {
    let mut reg = spherode_run::builtin_registry();
    for p in packages {
        load_plugin(&lib(p), &mut reg).unwrap_or_else(|e| panic!("load {p}: {e}"));
    }
    reg
}

/// The small dam break (fixed step, so two runs can be compared step by step) with Tait at
/// c = 20 m/s and 0.03 s of run.
fn dam() -> Pipeline {
    let mut p = spherode_core::pipeline::parse_pipeline(
        spherode_tests::SMALL_DAM,
        Path::new("plugin_dam.ron"),
    )
    .unwrap();
    p.sph.eos.kind = "tait".into();
    p.sph.eos.params = ron::from_str("(speed_of_sound: Some(20.0))").unwrap();
    p.run.duration = 0.03;
    p.run.fps = 100.0;
    p
}

/// Steps a CPU solver for `p` `steps` times and returns the world.
fn run_cpu(p: &Pipeline, reg: &Registry, steps: usize) -> World {
    let (mut world, mut solver) = spherode_sph::cpu_start(p, reg, &[]).unwrap();
    for _ in 0..steps {
        solver.step(&mut world).expect("step");
    }
    world
}

/// Largest distance between the same particle (by id) in two worlds.
fn max_distance(a: &World, b: &World) -> f32 {
    let (pa, pb) = (&a.particles, &b.particles);
    let mut at = vec![Vec3A::ZERO; pb.len()];
    for i in 0..pb.len() {
        at[pb.id[i] as usize] = pb.position[i];
    }
    (0..pa.len())
        .map(|i| pa.position[i].distance(at[pa.id[i] as usize]))
        .fold(0.0, f32::max)
}

/// How far the fluid's centre of mass fell from the start (m).
fn drop_of(start: &World, end: &World) -> f32 {
    let com = |w: &World| {
        let p = &w.particles;
        let f: Vec<usize> = (0..p.len())
            .filter(|&i| p.phase[i] == Phase::Fluid)
            .collect();
        f.iter().map(|&i| p.position[i].y).sum::<f32>() / f.len() as f32
    };
    com(start) - com(end)
}

#[test]
fn plugin_symplectic_euler_matches_the_builtin() {
    let reg = registry(&["spherode-plugin-stepper"]);
    let builtin = run_cpu(&dam(), &reg, 200);
    let mut p = dam();
    p.sph.integrator.kind = "stepper.symplectic_euler".into();
    let plugin = run_cpu(&p, &reg, 200);
    let start = run_cpu(&dam(), &reg, 0);
    assert!(drop_of(&start, &plugin) > 1e-3, "the column falls");
    let d = max_distance(&builtin, &plugin);
    assert!(
        d < 1e-5,
        "plugin and built-in differ by {d} m after 200 steps"
    );
}

#[test]
fn plugin_verlet_agrees_with_the_builtin_velocity_verlet() {
    let reg = registry(&["spherode-plugin-stepper"]);
    let mut p = dam();
    p.sph.integrator.kind = "velocity_verlet".into();
    let builtin = run_cpu(&p, &reg, 200);
    p.sph.integrator.kind = "stepper.verlet".into();
    let plugin = run_cpu(&p, &reg, 200);
    let d = max_distance(&builtin, &plugin);
    assert!(
        d < 0.01 * p.scene.spacing,
        "textbook and predicted-velocity Verlet differ by {d} m"
    );
}

#[test]
fn cole_without_background_pressure_matches_tait() {
    let reg = registry(&["spherode-plugin-cole"]);
    let builtin = run_cpu(&dam(), &reg, 200);
    let mut p = dam();
    p.sph.eos.kind = "cole.tait".into();
    p.sph.eos.params = ron::from_str("(speed_of_sound: 20.0)").unwrap();
    let plugin = run_cpu(&p, &reg, 200);
    let d = max_distance(&builtin, &plugin);
    assert!(
        d < 1e-3 * p.scene.spacing,
        "tabulated Cole and built-in Tait differ by {d} m"
    );
    // A background pressure changes the law, and so the run: the column starts placed where
    // the law's density of each depth puts it (`world_build`), up to p_b/c² = 1.25 kg/m³
    // less dense (0.99 on average measured: the under-dense surface is clamped in both), and
    // moves otherwise.
    let mean_fluid_density = |w: &World| {
        let p = &w.particles;
        let fluid: Vec<f64> = (0..p.len())
            .filter(|&i| p.phase[i] == Phase::Fluid)
            .map(|i| p.density[i] as f64)
            .collect();
        fluid.iter().sum::<f64>() / fluid.len() as f64
    };
    let (plain_once, plain) = (run_cpu(&p, &reg, 1), run_cpu(&p, &reg, 50));
    p.sph.eos.params = ron::from_str("(speed_of_sound: 20.0, background_pressure: 500.0)").unwrap();
    let (shifted_once, shifted) = (run_cpu(&p, &reg, 1), run_cpu(&p, &reg, 50));
    let lighter = mean_fluid_density(&plain_once) - mean_fluid_density(&shifted_once);
    assert!(
        (0.5..1.5).contains(&lighter),
        "the start is {lighter} kg/m³ less dense"
    );
    assert!(max_distance(&plain, &shifted) > 1e-3 * p.scene.spacing);
}

/// The hydrostatic tank, without its settling phase, at a fixed step.
fn tank() -> Pipeline {
    let mut p = spherode_core::pipeline::load_pipeline(&spherode_tests::root_file(
        "pipelines/hydrostatic.ron",
    ))
    .unwrap();
    p.scene.settle = 0.0;
    p.sph.time_step.adaptive = false;
    p.sph.time_step.dt = 0.0005;
    p
}

/// Steps `p` 200 times; returns the last step's stats and the deepest fluid pressure.
fn settle_tank(p: &Pipeline, reg: &Registry) -> (spherode_core::StepStats, f32) {
    let (mut world, mut solver) = spherode_sph::cpu_start(p, reg, &[]).unwrap();
    let mut last = Default::default();
    for step in 0..200 {
        let s = solver.step(&mut world).expect("step");
        assert!(s.max_speed < 0.5, "step {step}: max speed {}", s.max_speed);
        last = s;
    }
    let bottom = world
        .particles
        .pressure
        .iter()
        .zip(&world.particles.phase)
        .filter(|(_, ph)| **ph == Phase::Fluid)
        .map(|(p, _)| *p)
        .fold(0.0, f32::max);
    (last, bottom)
}

#[test]
fn iisph_holds_a_tank_at_rest_density_as_dfsph_does() {
    let reg = registry(&["spherode-plugin-iisph"]);
    let mut p = tank();
    p.sph.pressure_solver.kind = "iisph.jacobi".into();
    let (iisph, bottom) = settle_tank(&p, &reg);
    assert!(
        iisph.pressure_iterations >= 2,
        "{} iterations",
        iisph.pressure_iterations
    );
    assert!(
        iisph.density_error < 0.01,
        "density error {}",
        iisph.density_error
    );
    // ρ0 g H at the floor of a 10 cm column is 981 Pa.
    assert!(
        (500.0..2000.0).contains(&bottom),
        "deepest pressure {bottom} Pa"
    );
    // The built-in implicit solver on the same unsettled tank: the same picture.
    p.sph.pressure_solver.kind = "dfsph".into();
    let (dfsph, _) = settle_tank(&p, &reg);
    assert!(
        iisph.density_error < 1.5 * dfsph.density_error + 0.002,
        "iisph {} vs dfsph {}",
        iisph.density_error,
        dfsph.density_error
    );
    assert!(
        iisph.max_speed < 1.5 * dfsph.max_speed + 0.05,
        "iisph {} vs dfsph {} m/s",
        iisph.max_speed,
        dfsph.max_speed
    );
}

/// A unit cube as OBJ text.
const CUBE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 8 7\nf 4 7 3\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n";

/// A dam break striking a soft cube, with every stage `stages` names (`None`: built-in).
fn erosion_scene(
    dir: &Path,
    integrator: &str,
    eos: &str,
    eos_params: &str,
    rest: &str,
) -> Pipeline {
    let cube = dir.join("cube.obj");
    std::fs::write(&cube, CUBE).unwrap();
    let text = format!(
        r#"(
    name: "plugin_everything",
    seed: 11,
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.3, 0.16, 0.05)),
        spacing: 0.01,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.08, 0.12, 0.05))],
        solids: [(
            mesh: {cube:?},
            scale: 0.04,
            translation: (0.13, 0.02, 0.025),
            material: (density: 1600.0, erodible_fraction: 0.5),
        )],
    ),
    sph: (
        integrator: (kind: "{integrator}"),
        eos: (kind: "{eos}", params: {eos_params}),
        time_step: (adaptive: false, dt: 0.0002),
        {rest}
    ),
    erosion: Some((model: (kind: "abrasion.wear", params: (abrasivity: 20.0, critical_stress: 0.5, suspend: true)))),
    run: (duration: 0.12, fps: 50.0),
    render: Some((renderer: (kind: "depthmap.depth"), width: 64, height: 48, video: false)),
    export: (ply: false, exporters: [(kind: "csv.particles")]),
)"#
    );
    spherode_core::pipeline::parse_pipeline(&text, &dir.join("everything.ron")).unwrap()
}

fn everything_registry() -> Registry {
    registry(&[
        "spherode-plugin-stepper",
        "spherode-plugin-cole",
        "spherode-plugin-iisph",
        "spherode-plugin-abrasion",
        "spherode-plugin-csv",
        "spherode-plugin-depthmap",
    ])
}

/// Runs `p` to its end with outputs in `out`; returns the simulation.
fn run_with_outputs(p: Pipeline, reg: &Registry, out: &Path) -> spherode_run::Simulation {
    let mut sim = spherode_run::Simulation::new(p, reg, out, None).expect("simulation");
    let stop = std::sync::atomic::AtomicBool::new(false);
    let end = sim.run(&stop, |_, _| Ok(())).expect("run");
    assert!(end.completed && end.steps > 0);
    sim
}

#[test]
fn a_pipeline_of_plugin_stages_runs_end_to_end_and_matches_its_builtin_twin() {
    let reg = everything_registry();
    let dir = spherode_tests::temp_dir("plugin-everything");
    let iisph = r#"pressure_solver: (kind: "iisph.jacobi"),"#;
    let p = erosion_scene(
        &dir,
        "stepper.symplectic_euler",
        "cole.tait",
        "(speed_of_sound: 20.0)",
        iisph,
    );
    for (kind, name) in [
        ("integrator", &p.sph.integrator.kind),
        ("eos", &p.sph.eos.kind),
        ("pressure_solver", &p.sph.pressure_solver.kind),
        ("erosion", &p.erosion.as_ref().unwrap().model.kind),
        ("exporter", &p.export.exporters[0].kind),
        ("renderer", &p.render.as_ref().unwrap().renderer.kind),
    ] {
        assert!(
            matches!(
                reg.origin_of(kind, name),
                Some(spherode_core::Origin::Plugin(_))
            ),
            "{kind} {name} comes from a plugin"
        );
    }
    let out = dir.join("out");
    let sim = run_with_outputs(p, &reg, &out);
    let rows = &sim.rows;
    let (first, last) = (rows.first().unwrap(), rows.last().unwrap());
    assert!(last.eroded_mass_fraction > 0.0, "the flow wore the cube");
    assert!(
        (last.total_mass - first.total_mass).abs() < 1e-5 * first.total_mass,
        "mass {} → {}",
        first.total_mass,
        last.total_mass
    );
    assert!(
        last.density_error < 0.2,
        "density error {}",
        last.density_error
    );
    for k in 0..rows.len() {
        let csv = out.join(format!("csv/frame_{k:05}.csv"));
        let text =
            std::fs::read_to_string(&csv).unwrap_or_else(|e| panic!("{}: {e}", csv.display()));
        assert!(text.starts_with("id,phase,x,y,z"), "{}", csv.display());
        let png = out.join(format!("frames/frame_{k:05}.png"));
        assert!(png.is_file(), "{} missing", png.display());
    }

    // The same pipeline with the built-in integrator and Tait law (what symplectic Euler
    // and Cole without background pressure equal) follows the same path. Compared over the
    // approach of the wave, before the first grain detaches: detachment is a threshold, so
    // afterwards a difference of a few ULPs may tip one grain a step earlier.
    let steps = |integrator: &str, eos: &str, params: &str| {
        let p = erosion_scene(&dir, integrator, eos, params, iisph);
        let mut sim = spherode_run::Simulation::without_outputs(p, &reg).unwrap();
        for _ in 0..300 {
            sim.step().unwrap();
        }
        sim.world
    };
    let plugins = steps(
        "stepper.symplectic_euler",
        "cole.tait",
        "(speed_of_sound: 20.0)",
    );
    let twin = steps("symplectic_euler", "tait", "(speed_of_sound: Some(20.0))");
    let d = max_distance(&plugins, &twin);
    assert!(
        d < 1e-3 * 0.01,
        "plugin stages and their built-in twins differ by {d} m"
    );
}

#[test]
fn the_abrasion_model_wears_detaches_and_conserves_mass() {
    let reg = everything_registry();
    let dir = spherode_tests::temp_dir("plugin-abrasion");
    let p = erosion_scene(&dir, "leapfrog", "tait", "(speed_of_sound: Some(20.0))", "");
    let mut sim = spherode_run::Simulation::without_outputs(p, &reg).unwrap();
    let before = sim.world.particles.total_mass();
    let erodible: f32 = erodible_left(&sim.world);
    let mut eroded = 0.0;
    while sim.running() {
        eroded += sim.step().unwrap().eroded_mass;
    }
    let after = sim.world.particles.total_mass();
    assert!(
        (after - before).abs() < 1e-5 * before,
        "mass {before} → {after}"
    );
    assert!(
        eroded > 0.0 && erodible_left(&sim.world) < erodible,
        "nothing wore"
    );
    let carried: f32 = (0..sim.world.particles.len())
        .filter(|&i| sim.world.particles.phase[i] == Phase::Fluid)
        .map(|i| sim.world.particles.sediment[i])
        .sum();
    assert!(carried > 0.0, "suspend put worn mass into the water");
}

fn erodible_left(w: &World) -> f32 {
    let p = &w.particles;
    (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Solid)
        .map(|i| p.sediment[i])
        .sum()
}

/// A few splats in front of the default camera.
fn splats() -> (spherode_core::SplatCloud, spherode_core::Camera) {
    let mut s = spherode_core::SplatCloud::default();
    for (x, z) in [(0.0, 0.0), (0.3, -0.5), (-0.3, 0.5)] {
        s.positions.push(Vec3::new(x, 0.0, z));
        s.normals.push(Vec3::Z);
        s.colors.push([1.0, 0.5, 0.2]);
        s.radii.push(0.2);
    }
    let bounds = spherode_core::Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0));
    (s, spherode_core::Camera::fit(&bounds, 80, 60, 40.0))
}

#[test]
fn the_depth_and_normal_maps_draw_the_splats() {
    let reg = registry(&["spherode-plugin-depthmap"]);
    let (s, cam) = splats();
    let light = spherode_core::Lighting::default();
    let mut depth = reg
        .create::<RendererKind>("depthmap.depth", &ron::Value::Unit)
        .unwrap();
    let img = depth.render(&s, &cam, &light).unwrap();
    assert_eq!(
        (img.width, img.height, img.rgba.len()),
        (80, 60, 80 * 60 * 4)
    );
    let bg = light.background.map(|c| (c * 255.0 + 0.5) as u8);
    assert_eq!(
        &img.pixel(0, 0)[..3],
        &bg[..],
        "corners show the background"
    );
    let centre = img.pixel(40, 30);
    assert!(
        centre[0] > 40 && centre[0] == centre[1],
        "the centre splat is grey: {centre:?}"
    );
    let mut normals = reg
        .create::<RendererKind>("depthmap.normals", &ron::Value::Unit)
        .unwrap();
    let img = normals.render(&s, &cam, &light).unwrap();
    assert_eq!(
        img.pixel(40, 30),
        [128, 128, 255, 255],
        "+z is (0.5, 0.5, 1)"
    );
}

#[test]
fn the_csv_exporter_writes_one_row_per_particle() {
    let reg = registry(&["spherode-plugin-csv"]);
    let world = run_cpu(&dam(), &reg, 3);
    let mut ex = reg
        .create::<ExporterKind>("csv.particles", &ron::from_str("(walls: true)").unwrap())
        .unwrap();
    let dir = spherode_tests::temp_dir("plugin-csv");
    let frame = spherode_core::Frame {
        index: 7,
        time: world.time,
        steps: world.step,
        particles: &world.particles,
        spacing: 0.008,
    };
    ex.write(&frame, &dir).unwrap();
    let text = std::fs::read_to_string(dir.join("csv/frame_00007.csv")).unwrap();
    assert_eq!(text.lines().count(), world.particles.len() + 1);
    let first: Vec<&str> = text.lines().nth(1).unwrap().split(',').collect();
    let p = &world.particles;
    assert_eq!(first[0], p.id[0].to_string());
    assert_eq!(first[2].parse::<f32>().unwrap(), p.position[0].x);
}

#[test]
fn the_blobs_surface_meshes_every_snapshot_of_a_run() {
    let reg = registry(&["spherode-plugin-blobs"]);
    let mut p = dam();
    p.run.duration = 0.02;
    p.export.surface = Some(
        ron::from_str(r#"(reconstructor: (kind: "blobs.tetra", params: (cell: 1.0)))"#).unwrap(),
    );
    let dir = spherode_tests::temp_dir("plugin-blobs");
    let sim = run_with_outputs(p, &reg, &dir);
    assert!(sim.surface_meshes >= 2, "{} meshes", sim.surface_meshes);
    let obj = std::fs::read_to_string(dir.join("surface/frame_00000.obj")).unwrap();
    let faces = obj.lines().filter(|l| l.starts_with("f ")).count();
    let normals = obj.lines().filter(|l| l.starts_with("vn ")).count();
    assert!(
        faces > 100 && normals > 50,
        "{faces} faces, {normals} normals"
    );
}

// ------------------------------------------------------------------ refusals

/// The message of a plugin error, checking it names the testkit library and `stage`.
fn refusal(err: Error, stage: &str) -> String {
    match err {
        Error::Plugin { path, message } => {
            assert_eq!(path, lib("spherode-testplugin-kit"), "names the library");
            assert!(
                message.contains(stage),
                "names the stage {stage}: {message}"
            );
            message
        }
        other => panic!("expected Error::Plugin, got {other:?}"),
    }
}

/// One step of `p` on the CPU, which must fail.
fn failing_step(p: &Pipeline, reg: &Registry) -> Error {
    let (mut world, mut solver) = spherode_sph::cpu_start(p, reg, &[]).unwrap();
    for _ in 0..5 {
        if let Err(e) = solver.step(&mut world) {
            return e;
        }
    }
    panic!("five steps went through")
}

#[test]
fn an_integrator_returning_nan_or_panicking_is_refused_and_contained() {
    let reg = registry(&["spherode-testplugin-kit"]);
    let mut p = dam();
    p.sph.integrator.kind = "testkit.nan".into();
    let m = refusal(failing_step(&p, &reg), "testkit.nan (integrator)");
    assert!(m.contains("non-finite position"), "{m}");
    p.sph.integrator.kind = "testkit.panics".into();
    let m = refusal(failing_step(&p, &reg), "testkit.panics");
    assert!(
        m.contains("step panicked: testkit integrator refuses"),
        "{m}"
    );
    // The host goes on: a good pipeline still runs after the panic.
    p.sph.integrator.kind = "symplectic_euler".into();
    run_cpu(&p, &reg, 2);
}

#[test]
fn an_equation_of_state_with_nan_is_refused_at_set_up() {
    let reg = registry(&["spherode-testplugin-kit"]);
    let mut p = dam();
    p.sph.eos.kind = "testkit.nan".into();
    p.sph.eos.params = ron::Value::Unit;
    let e = spherode_sph::SphSetup::resolve(&p, &reg).expect_err("refused");
    let m = refusal(e, "testkit.nan (eos)");
    assert!(m.contains("is not finite"), "{m}");
}

#[test]
fn a_pressure_solver_returning_the_wrong_length_or_nan_is_refused() {
    let reg = registry(&["spherode-testplugin-kit"]);
    let mut p = tank();
    p.sph.pressure_solver.kind = "testkit.short".into();
    let m = refusal(failing_step(&p, &reg), "testkit.short (pressure_solver)");
    assert!(
        m.contains("accelerations and") && m.contains("particles"),
        "{m}"
    );
    p.sph.pressure_solver.kind = "testkit.nan".into();
    let m = refusal(failing_step(&p, &reg), "testkit.nan (pressure_solver)");
    assert!(m.contains("non-finite"), "{m}");
}

#[test]
fn an_impossible_phase_change_or_mass_from_nowhere_is_refused() {
    let reg = {
        let mut r = everything_registry();
        load_plugin(&lib("spherode-testplugin-kit"), &mut r).unwrap();
        r
    };
    let dir = spherode_tests::temp_dir("plugin-bad-erosion");
    for (model, want) in [
        ("testkit.deposit_fluid", "deposit needs a Sediment particle"),
        ("testkit.greedy", "would make mass"),
    ] {
        let mut p = erosion_scene(&dir, "symplectic_euler", "tait", "()", "");
        p.erosion.as_mut().unwrap().model.kind = model.into();
        p.erosion.as_mut().unwrap().model.params = ron::Value::Unit;
        let mut sim = spherode_run::Simulation::without_outputs(p, &reg).unwrap();
        let before = sim.world.particles.clone();
        let e = (0..600)
            .find_map(|_| sim.step().err())
            .unwrap_or_else(|| panic!("{model} was never refused"));
        let spherode_run::Error::Core(e) = e else {
            panic!("{model}: expected a core error, got {e}")
        };
        let m = refusal(e, &format!("{model} (erosion)"));
        assert!(m.contains(want), "{m}");
        assert_eq!(
            sim.world
                .particles
                .phase
                .iter()
                .filter(|p| **p == Phase::Solid)
                .count(),
            before.phase.iter().filter(|p| **p == Phase::Solid).count(),
            "a refused change list changes no phase"
        );
    }
}

#[test]
fn a_renderer_exporter_or_surface_breaking_the_rules_is_refused() {
    let mut reg = spherode_run::builtin_registry();
    let kit = load_plugin(&lib("spherode-testplugin-kit"), &mut reg).unwrap();
    let (s, cam) = splats();
    let mut r = reg
        .create::<RendererKind>("testkit.short", &ron::Value::Unit)
        .unwrap();
    let m = refusal(
        r.render(&s, &cam, &Default::default()).err().unwrap(),
        "testkit.short (renderer)",
    );
    assert!(
        m.contains("render returned 18880 bytes for a 80×60 RGBA image (19200 bytes)"),
        "{m}"
    );

    let world = run_cpu(&dam(), &reg, 1);
    let mut ex = reg
        .create::<ExporterKind>("testkit.panics", &ron::Value::Unit)
        .unwrap();
    let frame = spherode_core::Frame {
        index: 3,
        time: 0.0,
        steps: 1,
        particles: &world.particles,
        spacing: 0.008,
    };
    let dir = spherode_tests::temp_dir("plugin-bad-export");
    let m = refusal(ex.write(&frame, &dir).err().unwrap(), "testkit.panics");
    assert!(
        m.contains("write panicked: testkit exporter refuses frame 3"),
        "{m}"
    );

    let mut surface = kit
        .create_surface("testkit.bad_index", &ron::Value::Unit)
        .unwrap();
    let m = refusal(
        surface.reconstruct(&[Vec3::ZERO], 0.01).err().unwrap(),
        "testkit.bad_index (surface)",
    );
    assert!(m.contains("indexes past the 3 vertices"), "{m}");
    assert!(
        reg.origin_of("surface", "testkit.bad_index").is_some(),
        "the surface hook registered it"
    );
}

#[test]
fn a_plugin_built_for_abi_version_1_is_refused_saying_so() {
    let path = lib("spherode-testplugin-old-abi");
    let e = load_plugin(&path, &mut Registry::new()).err().unwrap();
    let Error::Plugin { message, .. } = e else {
        panic!("expected a plugin error")
    };
    assert!(
        message.contains(&format!(
            "the plugin was built for ABI version 1, this spherode speaks version {}",
            spherode_plugin_abi::ABI_VERSION
        )),
        "{message}"
    );
    assert_eq!(spherode_plugin_abi::ABI_VERSION, 2);
}
