//! Cost of plugin stages in the SPH solver, against the built-ins they stand in for.
//!
//! Steps the 32k-particle benchmark scene (`pipelines/bench_32k.ron`, fixed dt 2·10⁻⁴ s so
//! every variant does the same work per step) on the CPU solver, one rayon thread, with
//! - the built-in `symplectic_euler` and `tait` (c = 20 m/s);
//! - the `stepper.symplectic_euler` plugin integrator (one call per step, the arrays packed
//!   and lent, a callback for the force evaluation) and built-in `tait`;
//! - built-in `symplectic_euler` and the `cole.tait` plugin law (sampled once into a table).
//!
//! Rounds interleave the variants (a few steps each) and each variant's time per step is
//! its fastest round, so other load on the machine inflates no variant more than another.
//! `cargo bench -p spherode-tests --bench plugin_stages` (builds the cdylibs it loads).

use spherode_core::pipeline::load_pipeline;
use spherode_core::plugin_host::load_plugin;
use spherode_core::{Pipeline, Solver};
use spherode_tests::plugin_libs;
use std::time::Instant;

const ROUNDS: usize = 15;
const STEPS_PER_ROUND: usize = 4;

fn variant(base: &Pipeline, integrator: &str, eos: &str, eos_params: &str) -> Pipeline {
    let mut p = base.clone();
    p.sph.integrator.kind = integrator.into();
    p.sph.eos.kind = eos.into();
    p.sph.eos.params = ron::from_str(eos_params).expect("eos params");
    p.sph.time_step.adaptive = false;
    p.sph.time_step.dt = 2e-4;
    p
}

fn main() {
    // `cargo bench` passes `--bench`; nothing here takes arguments.
    let base = load_pipeline(&spherode_tests::root_file("pipelines/bench_32k.ron"))
        .expect("bench pipeline");
    let crates = ["spherode-plugin-stepper", "spherode-plugin-cole"];
    plugin_libs::build(&crates);
    let mut reg = spherode_run::builtin_registry();
    for c in crates {
        load_plugin(&plugin_libs::lib(c), &mut reg).expect("load plugin");
    }
    let tait = "(speed_of_sound: Some(20.0), gamma: 7.0, clamp_negative: true)";
    let cole = "(speed_of_sound: 20.0, gamma: 7.0, clamp_negative: true)";
    let variants = [
        (
            "builtin symplectic_euler + tait",
            variant(&base, "symplectic_euler", "tait", tait),
        ),
        (
            "plugin stepper.symplectic_euler + tait",
            variant(&base, "stepper.symplectic_euler", "tait", tait),
        ),
        (
            "builtin symplectic_euler + plugin cole.tait",
            variant(&base, "symplectic_euler", "cole.tait", cole),
        ),
    ];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("one-thread pool");
    pool.install(|| {
        let mut runs: Vec<_> = variants
            .iter()
            .map(|(name, p)| {
                let (world, solver) = spherode_sph::cpu_start(p, &reg, &[]).expect("world");
                (*name, world, solver, f64::INFINITY)
            })
            .collect();
        println!("{} particles", runs[0].1.particles.len());
        for _ in 0..ROUNDS {
            for (_, world, solver, best) in runs.iter_mut() {
                let t = Instant::now();
                for _ in 0..STEPS_PER_ROUND {
                    solver.step(world).expect("step");
                }
                let ms = t.elapsed().as_secs_f64() * 1e3 / STEPS_PER_ROUND as f64;
                *best = best.min(ms);
            }
        }
        let reference = runs[0].3;
        for (name, _, _, best) in &runs {
            println!(
                "{name:<46} {best:8.2} ms/step  ({:+.1} % against the built-ins)",
                100.0 * (best / reference - 1.0)
            );
        }
    });
}
