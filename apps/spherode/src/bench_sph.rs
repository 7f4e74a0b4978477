//! `spherode bench sph`: solver throughput on the benchmark scene for each backend, neighbor
//! search and pressure solver, with the split by phase, at one or more particle counts.

use crate::out::outln;
use spherode_core::pipeline::Backend;
use spherode_core::registry::NeighborSearchKind;
use spherode_core::{Neighborhoods, Phase, PhaseTimes, Registry};
use spherode_run::Simulation;
use spherode_sph::bench;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `spherode bench sph`.
#[derive(clap::Args, Debug, Clone)]
pub struct BenchSphArgs {
    /// Fluid particle counts to run (comma separated); the scene is bench_32k scaled.
    #[arg(long, value_delimiter = ',', default_value = "32768")]
    pub particles: Vec<usize>,
    /// Timed steps per run (after the warm-up).
    #[arg(long, default_value_t = 50)]
    pub steps: u64,
    /// Untimed steps first, so buffers are sized and caches warm.
    #[arg(long, default_value_t = 5)]
    pub warmup: u64,
    /// Neighbor searches to compare (comma separated).
    #[arg(long, value_delimiter = ',', default_value = "sorted_grid,hash_grid")]
    pub neighbor_search: Vec<String>,
    /// Pressure solvers to compare (comma separated): `wcsph`, `dfsph`.
    #[arg(long, value_delimiter = ',', default_value = "wcsph")]
    pub pressure_solver: Vec<String>,
    /// Backends to compare (comma separated): `cpu`, `wgpu`. The GPU builds its own grid, so
    /// a `wgpu` run takes `sorted_grid` whatever `--neighbor-search` lists.
    #[arg(long, value_delimiter = ',', default_value = "cpu")]
    pub backend: Vec<String>,
    /// Pipeline to scale instead of the built-in bench_32k.
    #[arg(long)]
    pub pipeline: Option<PathBuf>,
    /// Print one JSON object on stdout (settings and a row per run) instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Size limits, checked for every particle count before any runs.
    #[command(flatten)]
    pub limits: crate::limits::LimitArgs,
}

/// Runs the benchmark and prints one line per (particle count, neighbor search, pressure
/// solver).
pub fn run(args: &BenchSphArgs, registry: &Registry) -> anyhow::Result<()> {
    let base = match &args.pipeline {
        Some(path) => spherode_core::pipeline::load_pipeline(path)?,
        None => bench::bench_32k()?,
    };
    let backends = args
        .backend
        .iter()
        .map(|b| {
            b.parse::<Backend>()
                .map_err(|e| anyhow::anyhow!("--backend: {e}"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    // Every run: (backend, neighbor search, pressure solver); the GPU's grid is its own.
    let mut variants: Vec<(Backend, &str, &str)> = Vec::new();
    for &backend in &backends {
        for search in &args.neighbor_search {
            let search = match backend {
                Backend::Wgpu => "sorted_grid",
                Backend::Cpu => search.as_str(),
            };
            for solver in &args.pressure_solver {
                if !variants.contains(&(backend, search, solver)) {
                    variants.push((backend, search, solver));
                }
            }
        }
    }
    // The adapter a wgpu run uses (named so a figure says what card gave it).
    let adapter = if backends.contains(&Backend::Wgpu) {
        Some(
            spherode_gpu::context()
                .map_err(|e| anyhow::anyhow!("--backend wgpu: {e}"))?
                .describe(),
        )
    } else {
        None
    };
    if !args.json {
        outln!(
            "{} rayon threads; {} timed steps after {} warm-up steps",
            rayon::current_num_threads(),
            args.steps,
            args.warmup
        )?;
        if let Some(a) = &adapter {
            outln!("GPU adapter: {a}")?;
        }
        outln!(
            "{:>9} {:>9} {:>7} {:>13} {:>6} {:>9} {:>12} {:>10} | ms/step: {:>9} {:>8} {:>8} {:>8} {:>9} | {:>8} | {:>12} | {:>9} | {:>6}",
            "fluid", "total", "backend", "search", "solver", "steps/s", "Mpart-st/s", "ns/pt-st", "neighbors", "density", "forces", "pressure", "integrate",
            "find ms", "cpu ms/step", "s/sim-s", "iters"
        )?;
    }
    // Every particle count is checked before the first runs.
    for &n in &args.particles {
        let size = spherode_run::size::scene_estimate(&bench::scaled(&base, n))?;
        let what = format!("--particles {n}");
        args.limits
            .limits()
            .check(&size, &what, spherode_run::size::COUNT_HINT)?;
    }
    let mut rows = Vec::new();
    for &n in &args.particles {
        let p0 = bench::scaled(&base, n);
        let size = spherode_run::size::scene_estimate(&p0)?;
        let what = format!("--particles {n}");
        if let Some(w) = size.warning(&what, spherode_run::size::COUNT_HINT) {
            eprintln!("warning: {w}");
        }

        for &(backend, search, solver) in &variants {
            let mut p = p0.clone();
            p.sph.backend = backend;
            if p.sph.neighbor_search.kind != search {
                // Another search: its own default params, not the pipeline's.
                p.sph.neighbor_search = spherode_core::pipeline::StageSpec::named(search);
            }
            if p.sph.pressure_solver.kind != solver {
                p.sph.pressure_solver = spherode_core::pipeline::StageSpec::named(solver);
            }
            // The run's own set-up and step (frame schedule included), writing nothing, so
            // these figures are what `spherode run` gets.
            let mut sim = Simulation::without_outputs(p.clone(), registry)?;
            let fluid = sim.world.particles.count(Phase::Fluid);
            sim.start()?;
            for _ in 0..args.warmup {
                sim.step()?;
            }
            let mut times = PhaseTimes::default();
            let mut iterations = 0u64;
            let cpu0 = cpu_seconds();
            let t0 = sim.world.time;
            let start = Instant::now();
            for _ in 0..args.steps {
                let stats = sim.step()?;
                times.accumulate(&stats.times);
                iterations += u64::from(stats.pressure_iterations + stats.divergence_iterations);
            }
            let secs = start.elapsed().as_secs_f64();
            let cpu_ms = cpu_seconds()
                .zip(cpu0)
                .map(|(b, a)| (b - a) * 1e3 / args.steps as f64);
            let steps_per_s = args.steps as f64 / secs;
            // The figure a user measures: wall seconds per simulated second.
            let per_sim_s = secs / (sim.world.time - t0).max(1e-12);
            let pps = steps_per_s * fluid as f64;
            let per = |x: f64| x / args.steps as f64;
            sim.sync()?;
            let iterations = iterations as f64 / args.steps as f64;
            // The search alone is a CPU stage; the GPU's grid is timed within its step.
            let h = p.sph.support_ratio * p.scene.spacing;
            let find_ms = match backend {
                Backend::Cpu => Some(time_find(registry, &p.sph.neighbor_search, &sim.world, h)?),
                Backend::Wgpu => None,
            };
            if args.json {
                rows.push(serde_json::json!({
                    "fluid": fluid,
                    "total": sim.world.particles.len(),
                    "backend": backend.as_str(),
                    "search": search,
                    "pressure_solver": solver,
                    "wall_seconds_per_simulated_second": per_sim_s,
                    "steps_per_second": steps_per_s,
                    "m_particle_steps_per_second": pps / 1e6,
                    "ns_per_particle_step": 1e9 / pps,
                    "ms_per_step": {
                        "neighbors": per(times.neighbors),
                        "density": per(times.density),
                        "forces": per(times.forces),
                        "pressure": per(times.pressure),
                        "integrate": per(times.integrate + times.erosion),
                        "total": per(times.total()),
                    },
                    "find_ms": find_ms,
                    "cpu_ms_per_step": cpu_ms,
                    "pressure_iterations_per_step": iterations,
                }));
                continue;
            }
            outln!(
                "{:>9} {:>9} {:>7} {:>13} {:>6} {:>9.1} {:>12.2} {:>10.1} | {:>18.2} {:>8.2} {:>8.2} {:>8.2} {:>9.2} | {:>8} | {:>12} | {:>9.1} | {:>6.1}",
                fluid,
                sim.world.particles.len(),
                backend.as_str(),
                search,
                solver,
                steps_per_s,
                pps / 1e6,
                1e9 / pps,
                per(times.neighbors),
                per(times.density),
                per(times.forces),
                per(times.pressure),
                per(times.integrate + times.erosion),
                find_ms.map_or_else(|| "n/a".into(), |f| format!("{f:.2}")),
                cpu_ms.map(|c| format!("{c:.2}")).unwrap_or_else(|| "n/a".into()),
                per_sim_s,
                iterations,
            )?;
        }
    }
    if args.json {
        let v = serde_json::json!({
            "bench": "sph",
            "threads": rayon::current_num_threads(),
            "adapter": adapter,
            "steps": args.steps,
            "warmup": args.warmup,
            "runs": rows,
        });
        outln!("{v}")?;
    }
    Ok(())
}

/// Milliseconds per call of the search alone on the fluid positions (the figure
/// CompactNSearch and friends report), through the registry's trait object.
fn time_find(
    registry: &Registry,
    spec: &spherode_core::pipeline::StageSpec,
    world: &spherode_core::World,
    h: f32,
) -> anyhow::Result<f64> {
    let p = &world.particles;
    let pos: Vec<_> = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .map(|i| p.position[i])
        .collect();
    let mut s = registry.create::<NeighborSearchKind>(&spec.kind, &spec.params)?;
    let mut out = Neighborhoods::default();
    s.find(&pos, h, &mut out);
    let reps = 10;
    let t = Instant::now();
    for _ in 0..reps {
        s.find(&pos, h, &mut out);
    }
    Ok(t.elapsed().as_secs_f64() * 1e3 / reps as f64)
}

/// CPU time (user + system) this process has used, in seconds, where the OS tells it
/// (Linux `/proc/self/stat`); on a shared machine it shows the cost that wall time hides.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are the 12th and 13th.
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}
