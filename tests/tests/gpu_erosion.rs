//! Erosion on the wgpu backend against the CPU's: water over a bed of soft solid particles
//! (both models, both stress measures, WCSPH and DFSPH), and grains settling onto a bed in
//! still water. The device runs the same models (`spherode_sph::erosion`) as WGSL passes, so
//! what the bed loses, how many particles detach and deposit, and where the mass goes must
//! agree with the CPU within the spread two orderings of float sums give, and total mass must
//! hold on the device to f32 round-off.

use spherode_core::pipeline::{ErosionSettings, FluidBlock, Material, SolidSpec, StageSpec};
use spherode_core::{Aabb, Phase, Pipeline, PointCloud, Solver, Vec3, World};
use spherode_gpu::sph::WgpuSolver;
use spherode_sph::{build_world, CpuSolver, SphSetup};

const S: f32 = 0.02;

fn gpu_or_skip(test: &str) -> bool {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    spherode_tests::gpu_available_or_skip(test, adapter.as_deref())
}

/// A 0.4 × 0.2 × 0.08 m channel: a block of water moving along +x at 1.5 m/s over a
/// two-layer bed of a soft cohesive solid (Partheniades, τc = 5 Pa, M = 200 kg/(m²·s)).
fn channel(kind: &str, params: &str) -> Pipeline {
    let mut p = Pipeline {
        seed: 7,
        ..Default::default()
    };
    p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::new(0.4, 0.2, 0.08));
    p.scene.spacing = S;
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::new(0.0, 2.05 * S, 0.0),
        max: Vec3::new(0.2, 2.05 * S + 0.06, 0.08),
        velocity: Vec3::new(1.5, 0.0, 0.0),
        jitter: 0.1,
    }];
    p.scene.solids = vec![SolidSpec {
        mesh: "bed.obj".into(),
        material: Material {
            cohesive: true,
            critical_stress: 5.0,
            erosion_rate: 200.0,
            ..Material::default()
        },
        ..Default::default()
    }];
    p.sph.artificial_viscosity = 0.05;
    p.sph.xsph = 0.5;
    p.erosion = Some(ErosionSettings {
        model: StageSpec {
            kind: kind.into(),
            params: ron::from_str(params).unwrap(),
        },
        law: None,
    });
    p
}

/// The channel with the main demo's solver settings (`pipelines/spot_erosion.ron`):
/// Müller's kernels, Tait, leapfrog, wall friction.
fn demo_channel(kind: &str, params: &str) -> Pipeline {
    let mut p = channel(kind, params);
    let k = &mut p.sph.kernels;
    k.density = "poly6".into();
    k.pressure = "spiky".into();
    k.viscosity = "viscosity".into();
    k.surface_tension = "poly6".into();
    p.sph.eos = StageSpec::named("tait");
    p.sph.integrator = StageSpec::named("leapfrog");
    p.sph.boundary.friction = 0.1;
    p.sph.xsph = 0.3;
    p
}

/// The channel's bed: 20 × 2 × 4 particles on the floor lattice.
fn bed() -> PointCloud {
    let mut positions = Vec::new();
    for i in 0..20 {
        for j in 0..2 {
            for k in 0..4 {
                positions.push((Vec3::new(i as f32, j as f32, k as f32) + 0.5) * S);
            }
        }
    }
    let normals = vec![Vec3::Y; positions.len()];
    PointCloud {
        positions,
        normals,
        colors: None,
    }
}

/// What a run did, summed over its steps and read from its end state.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    /// Σ eroded and deposited mass the steps reported (kg).
    eroded: f64,
    deposited: f64,
    /// Erodible mass the bed's solids lost (kg).
    bed_spent: f64,
    /// Particles that are sediment at the end, and solids.
    grains: usize,
    solids: usize,
    /// Sediment the water carries at the end (kg).
    carried: f64,
    /// Total mass at the start and at the end (kg, `Particles::total_mass`).
    mass: (f64, f64),
    /// Milliseconds the steps reported for erosion.
    erosion_ms: f64,
}

fn erodible(w: &World) -> f64 {
    let p = &w.particles;
    (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Solid)
        .map(|i| p.sediment[i] as f64)
        .sum()
}

/// Runs `p` from `start` on `solver` for `t` simulated seconds.
fn run(solver: &mut dyn Solver, start: &World, t: f64) -> (Outcome, World) {
    let mut w = start.clone();
    let (mut eroded, mut deposited, mut erosion_ms) = (0.0, 0.0, 0.0);
    while w.time < t {
        let s = solver.step(&mut w).unwrap_or_else(|e| panic!("{e}"));
        eroded += s.eroded_mass;
        deposited += s.deposited_mass;
        erosion_ms += s.times.erosion;
    }
    solver.sync(&mut w).unwrap();
    let p = &w.particles;
    let carried = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .map(|i| p.sediment[i] as f64)
        .sum();
    let outcome = Outcome {
        eroded,
        deposited,
        bed_spent: erodible(start) - erodible(&w),
        grains: p.count(Phase::Sediment),
        solids: p.count(Phase::Solid),
        carried,
        mass: (start.particles.total_mass(), p.total_mass()),
        erosion_ms,
    };
    (outcome, w)
}

/// The start world of `p` with `solids`, and its CPU and GPU runs for `t` seconds.
fn both(p: &Pipeline, solids: &[PointCloud], t: f64) -> (Outcome, Outcome, World) {
    let reg = spherode_run::builtin_registry();
    let setup = SphSetup::resolve(p, &reg).unwrap();
    let start = build_world(&setup, solids).unwrap();
    let mut gpu = WgpuSolver::new(setup, &start).unwrap_or_else(|e| panic!("{e}"));
    let (g, gw) = run(&mut gpu, &start, t);
    let mut cpu = CpuSolver::from_pipeline(p, &reg).unwrap();
    let (c, _) = run(&mut cpu, &start, t);
    eprintln!("cpu: {c:?}\ngpu: {g:?}");
    (c, g, gw)
}

fn close(what: &str, cpu: f64, gpu: f64, rel: f64) {
    assert!(
        (gpu - cpu).abs() <= rel * cpu.abs(),
        "{what}: cpu {cpu}, gpu {gpu} (allowed {:.0} %)",
        100.0 * rel
    );
}

fn close_count(what: &str, cpu: usize, gpu: usize) {
    let allowed = 3.max(cpu / 4);
    assert!(
        cpu.abs_diff(gpu) <= allowed,
        "{what}: cpu {cpu}, gpu {gpu} (allowed ±{allowed})"
    );
}

#[test]
fn shear_threshold_wears_the_bed_on_the_gpu_as_on_the_cpu() {
    if !gpu_or_skip("shear_threshold on wgpu") {
        return;
    }
    for stress in ["velocity", "traction"] {
        let p = channel("shear_threshold", &format!("(stress: \"{stress}\")"));
        let (c, g, _) = both(&p, &[bed()], 0.1);
        assert!(
            c.bed_spent > 0.0 && c.grains > 0,
            "{stress}: the CPU eroded nothing"
        );
        close(
            &format!("{stress}: bed spent"),
            c.bed_spent,
            g.bed_spent,
            0.15,
        );
        close_count(&format!("{stress}: grains"), c.grains, g.grains);
        // Detaching moves no mass: the device's masses are the start's, bit for bit.
        assert_eq!(g.mass.0, g.mass.1, "{stress}: total mass on the GPU");
        close(&format!("{stress}: eroded"), c.eroded, g.eroded, 0.15);
        // Erosion is timed apart on the device too, where it has timestamp queries.
        assert!(c.erosion_ms > 0.0, "{stress}: no erosion time on the CPU");
        if spherode_gpu::context().is_ok_and(|ctx| ctx.has_timestamps()) {
            assert!(g.erosion_ms > 0.0, "{stress}: no erosion time on the GPU");
        }
    }
}

#[test]
fn sediment_transport_carries_eroded_mass_on_the_gpu_as_on_the_cpu() {
    if !gpu_or_skip("sediment_transport on wgpu") {
        return;
    }
    for solver in ["wcsph", "dfsph", "the demo's"] {
        let mut p = match solver {
            "the demo's" => demo_channel("sediment_transport", "()"),
            _ => channel("sediment_transport", "(suspended_fraction: 0.5)"),
        };
        if solver == "dfsph" {
            p.sph.pressure_solver = StageSpec::named(solver);
        }
        let (c, g, _) = both(&p, &[bed()], 0.1);
        assert!(c.carried > 0.0, "{solver}: the CPU's water carries nothing");
        close(
            &format!("{solver}: bed spent"),
            c.bed_spent,
            g.bed_spent,
            0.2,
        );
        close(&format!("{solver}: eroded"), c.eroded, g.eroded, 0.2);
        close(&format!("{solver}: carried"), c.carried, g.carried, 0.2);
        close_count(&format!("{solver}: grains"), c.grains, g.grains);
        let drift = (g.mass.1 - g.mass.0).abs() / g.mass.0;
        assert!(
            drift < 1e-5,
            "{solver}: total mass on the GPU drifted by {drift:e}"
        );
    }
}

#[test]
fn grains_in_still_water_deposit_on_the_gpu_as_on_the_cpu() {
    if !gpu_or_skip("deposition on wgpu") {
        return;
    }
    // A still tank over a bed that never erodes, with 3 mm quartz grains released 2–5
    // spacings above it: they sink at ~0.19 m/s, rest 0.02 s on the bed and deposit.
    let s = 0.01;
    let mut p = Pipeline {
        seed: 11,
        ..Default::default()
    };
    p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::new(0.08, 0.12, 0.08));
    p.scene.spacing = s;
    p.sph.pressure_solver = StageSpec::named("dfsph");
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::ZERO,
        max: Vec3::new(0.08, 0.08, 0.08),
        ..Default::default()
    }];
    let material = Material {
        density: 2650.0,
        grain_diameter: 3e-3,
        critical_stress: 1e6,
        erosion_rate: 1.0,
        cohesive: true,
        erodible_fraction: 1.0,
    };
    p.scene.solids = vec![SolidSpec {
        mesh: "bed.obj".into(),
        material,
        ..Default::default()
    }];
    p.erosion = Some(ErosionSettings {
        model: StageSpec {
            kind: "sediment_transport".into(),
            params: ron::from_str("(rest_time: 0.02)").unwrap(),
        },
        law: None,
    });
    let mut positions = Vec::new();
    for i in 0..8 {
        for k in 0..8 {
            positions.push(Vec3::new(i as f32 + 0.5, 0.5, k as f32 + 0.5) * s);
        }
    }
    let bed = PointCloud {
        normals: vec![Vec3::Y; positions.len()],
        positions,
        colors: None,
    };
    let reg = spherode_run::builtin_registry();
    let setup = SphSetup::resolve(&p, &reg).unwrap();
    let mut start = build_world(&setup, &[bed]).unwrap();
    // Grains beside water particles in the middle of the tank, half a spacing off the
    // lattice (outside the water's sums, so the water stays at rest).
    let at: Vec<_> = (0..start.particles.len())
        .filter(|&i| {
            let x = start.particles.position[i];
            start.particles.phase[i] == Phase::Fluid
                && x.y > 0.03
                && x.y < 0.05
                && (x.x - 0.04).abs() < 0.02
                && (x.z - 0.04).abs() < 0.02
        })
        .map(|i| start.particles.position[i] + spherode_core::Vec3A::splat(0.5 * s))
        .collect();
    assert!(at.len() >= 8, "{} grains", at.len());
    for x in &at {
        let m = material.density * s * s * s;
        start
            .particles
            .push(*x, spherode_core::Vec3A::ZERO, m, Phase::Sediment);
    }
    let mut gpu = WgpuSolver::new(setup, &start).unwrap_or_else(|e| panic!("{e}"));
    let (g, gw) = run(&mut gpu, &start, 0.5);
    let mut cpu = CpuSolver::from_pipeline(&p, &reg).unwrap();
    let (c, _) = run(&mut cpu, &start, 0.5);
    eprintln!("cpu: {c:?}\ngpu: {g:?}");
    let solids0 = start.particles.count(Phase::Solid);
    let (dc, dg) = (c.solids - solids0, g.solids - solids0);
    assert!(
        dc * 10 >= at.len() * 9,
        "cpu: {dc} of {} deposited",
        at.len()
    );
    assert!(
        dg * 10 >= at.len() * 9,
        "gpu: {dg} of {} deposited",
        at.len()
    );
    close("deposited mass", c.deposited, g.deposited, 0.15);
    // Deposited grains are walls again: their ψ grows to Akinci's weight of the bed as it
    // now is, and every one is still on the bed.
    let q = &gw.particles;
    for i in (0..q.len()).filter(|&i| q.phase[i] == Phase::Solid) {
        assert!(q.psi[i] > 0.0, "deposited particle {i} has ψ {}", q.psi[i]);
        assert!(q.position[i].y < 0.05, "solid {i} at {}", q.position[i].y);
    }
    let drift = (g.mass.1 - g.mass.0).abs() / g.mass.0;
    assert!(drift < 1e-5, "total mass on the GPU drifted by {drift:e}");
}

#[test]
fn an_eroding_run_on_the_gpu_gives_the_same_bytes_twice() {
    if !gpu_or_skip("erosion determinism on wgpu") {
        return;
    }
    let p = channel("sediment_transport", "()");
    let reg = spherode_run::builtin_registry();
    let once = || {
        let setup = SphSetup::resolve(&p, &reg).unwrap();
        let start = build_world(&setup, &[bed()]).unwrap();
        let mut gpu = WgpuSolver::new(setup, &start).unwrap();
        let (o, w) = run(&mut gpu, &start, 0.05);
        assert!(o.eroded > 0.0, "nothing eroded: {o:?}");
        let p = w.particles;
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        (
            p.position
                .iter()
                .flat_map(|x| x.to_array())
                .map(f32::to_bits)
                .collect::<Vec<_>>(),
            p.phase.clone(),
            bits(&p.sediment),
            bits(&p.mass),
            bits(&p.psi),
        )
    };
    assert!(once() == once(), "two runs differ");
}
