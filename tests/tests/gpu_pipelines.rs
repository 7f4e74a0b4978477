//! Every shipped pipeline with fluid in it, on the wgpu backend beside the CPU one: read from
//! `pipelines/` (so a new pipeline joins by being there), coarsened to a few thousand fluid
//! particles so a software adapter runs it in seconds, both backends stepped 50 times from
//! the same world. They must agree: mean density within 0.5 %, the fluid's centre of mass
//! within 0.1 h, the total mass exactly. The GPU must run every one of them.

use spherode_core::pipeline::{load_pipeline, Backend};
use spherode_core::{Phase, Pipeline, Solver, World};
use spherode_gpu::sph::WgpuSolver;
use spherode_sph::{CpuSolver, SphSetup};
use std::path::PathBuf;

/// Fluid particles each pipeline is coarsened to, at most.
const FLUID: f32 = 6000.0;
const STEPS: usize = 50;

/// The shipped pipelines that have fluid, by file name.
fn shipped() -> Vec<(String, Pipeline)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../pipelines");
    let mut out: Vec<(String, Pipeline)> = std::fs::read_dir(&dir)
        .expect("pipelines/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|path| {
            let p = load_pipeline(&path).unwrap_or_else(|e| panic!("{e}"));
            (path.file_name().unwrap().to_string_lossy().into_owned(), p)
        })
        .filter(|(_, p)| !p.scene.fluid.is_empty())
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// `p` with its spacing grown until its fluid blocks hold about [`FLUID`] particles.
fn coarsened(mut p: Pipeline) -> Pipeline {
    let s = p.scene.spacing;
    let volume: f32 = p
        .scene
        .fluid
        .iter()
        .map(|b| (b.max - b.min).max(glam::Vec3::ZERO))
        .map(|e| e.x * e.y * e.z)
        .sum();
    let n = volume / (s * s * s);
    if n > FLUID {
        p.scene.spacing = s * (n / FLUID).cbrt();
    }
    p.scene.settle = 0.0;
    p
}

struct State {
    com: glam::Vec3,
    mean_density: f64,
    mass: f64,
}

fn state(w: &World) -> State {
    let p = &w.particles;
    let fluid: Vec<usize> = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .collect();
    let n = fluid.len().max(1) as f32;
    State {
        com: fluid
            .iter()
            .map(|&i| glam::Vec3::from(p.position[i]))
            .sum::<glam::Vec3>()
            / n,
        mean_density: fluid.iter().map(|&i| p.density[i] as f64).sum::<f64>() / n as f64,
        mass: p.mass.iter().map(|&m| m as f64).sum(),
    }
}

fn step(solver: &mut dyn Solver, world: &mut World, name: &str) -> State {
    for _ in 0..STEPS {
        solver.step(world).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    solver.sync(world).unwrap_or_else(|e| panic!("{name}: {e}"));
    state(world)
}

#[test]
fn every_shipped_pipeline_runs_on_wgpu_as_on_the_cpu() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("shipped pipelines on wgpu", adapter.as_deref()) {
        return;
    }
    let reg = spherode_run::builtin_registry();
    let pipelines = shipped();
    assert!(pipelines.len() >= 6, "{} pipelines", pipelines.len());
    let mut ran = 0;
    for (name, p) in pipelines {
        let mut p = coarsened(p);
        p.sph.backend = Backend::Wgpu;
        let setup = SphSetup::resolve(&p, &reg).unwrap_or_else(|e| panic!("{name}: {e}"));
        if let Err(e) = spherode_sph::check_backend(&setup, &reg) {
            panic!("{name}: refused on the GPU: {e}");
        }
        let h = setup.h;
        let start = spherode_run::initial_world(&setup).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut gpu_world = start.clone();
        let mut gpu = WgpuSolver::new(setup, &gpu_world).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut cpu_world = start.clone();
        let mut cpu = CpuSolver::from_pipeline(&p, &reg).unwrap_or_else(|e| panic!("{name}: {e}"));
        let c = step(&mut cpu, &mut cpu_world, &name);
        let g = step(&mut gpu, &mut gpu_world, &name);
        let fluid = start.particles.count(Phase::Fluid);
        let com = (c.com - g.com).length();
        let rho = (c.mean_density - g.mean_density).abs() / c.mean_density;
        eprintln!(
            "{name}: {fluid} fluid particles, {} solver, {STEPS} steps to t = {:.4} s (cpu) / {:.4} s (gpu): \
             centre of mass apart {:.3} h, mean density {:.2} / {:.2} kg/m³ ({:.3} %)",
            p.sph.pressure_solver.kind,
            cpu_world.time,
            gpu_world.time,
            com / h,
            c.mean_density,
            g.mean_density,
            100.0 * rho
        );
        assert!(
            com < 0.1 * h,
            "{name}: centres of mass {:?} vs {:?}",
            c.com,
            g.com
        );
        assert!(
            rho < 0.005,
            "{name}: mean densities {} vs {}",
            c.mean_density,
            g.mean_density
        );
        assert_eq!(c.mass, g.mass, "{name}: total mass");
        ran += 1;
    }
    assert!(ran >= 6, "only {ran} pipelines ran on the GPU");
}
