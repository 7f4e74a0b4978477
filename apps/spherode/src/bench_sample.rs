//! `spherode bench sample`: samples per second of every registered sampler on one mesh.

use crate::out::outln;
use spherode_core::registry::SamplerKind;
use spherode_core::{NormalSource, Registry, SampleRequest};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `spherode bench sample`.
#[derive(clap::Args, Debug, Clone)]
pub struct BenchSampleArgs {
    /// The mesh to sample.
    #[arg(long, default_value = "assets/bunny.obj")]
    pub mesh: PathBuf,
    /// Points for alias, cdf and other surface samplers.
    #[arg(short = 'n', long, default_value_t = 4_000_000)]
    pub count: usize,
    /// Points for seed_linear (O(triangles) per point, so far fewer by default).
    #[arg(long, default_value_t = 20_000)]
    pub linear_count: usize,
    /// Points for poisson_disk.
    #[arg(long, default_value_t = 100_000)]
    pub poisson_count: usize,
    /// Lattice spacing for volume (default: the mesh's longest side / 100).
    #[arg(long)]
    pub spacing: Option<f32>,
    /// Normal source for surface samplers.
    #[arg(long, default_value = "face", value_parser = |s: &str| s.parse::<NormalSource>())]
    pub normals: NormalSource,
    /// Runs per sampler; the fastest is reported.
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Only these samplers (comma separated; default: every registered one).
    #[arg(long, value_delimiter = ',')]
    pub only: Vec<String>,
    /// Print one JSON object on stdout (settings and a row per sampler) instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Runs each sampler `repeat` times and prints its best time and samples per second.
pub fn run(args: &BenchSampleArgs, registry: &Registry) -> anyhow::Result<()> {
    let mesh = spherode_sampling::load_obj(&args.mesh)?;
    let spacing = args
        .spacing
        .unwrap_or_else(|| mesh.bounds().size().max_element() / 100.0);
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t);
    }
    let pool = pool.build()?;
    let names: Vec<String> = if args.only.is_empty() {
        registry.names::<SamplerKind>()
    } else {
        args.only.clone()
    };
    if !args.json {
        outln!(
            "{}: {} triangles, {} threads, best of {}",
            args.mesh.display(),
            mesh.triangles.len(),
            pool.current_num_threads(),
            args.repeat.max(1)
        )?;
        outln!(
            "{:<14} {:>10} {:>10} {:>14}",
            "sampler",
            "points",
            "seconds",
            "M samples/s"
        )?;
    }
    let mut rows = Vec::new();
    for name in names {
        let sampler = registry.create::<SamplerKind>(&name, &ron::Value::Unit)?;
        let count = match name.as_str() {
            "seed_linear" => args.linear_count,
            "poisson_disk" => args.poisson_count,
            _ => args.count,
        };
        let request = SampleRequest {
            count,
            spacing: (name == "volume").then_some(spacing),
            seed: 1,
            normals: args.normals,
        };
        let size = spherode_run::size::cloud_estimate(&mesh, &name, &request);
        if let Some(w) = spherode_run::size::sample_warning(&name, &request, &size) {
            eprintln!("warning: {w}");
        }
        let mut best = f64::INFINITY;
        let mut points = 0;
        for _ in 0..args.repeat.max(1) {
            let t0 = Instant::now();
            let s = pool.install(|| sampler.sample(&mesh, &request))?;
            best = best.min(t0.elapsed().as_secs_f64());
            points = s.cloud.len();
        }
        if args.json {
            rows.push(serde_json::json!({
                "sampler": name,
                "points": points,
                "seconds": best,
                "m_samples_per_second": points as f64 / best / 1e6,
            }));
            continue;
        }
        outln!(
            "{name:<14} {points:>10} {best:>10.4} {:>14.2}",
            points as f64 / best / 1e6
        )?;
    }
    if args.json {
        let v = serde_json::json!({
            "bench": "sample",
            "mesh": args.mesh,
            "triangles": mesh.triangles.len(),
            "threads": pool.current_num_threads(),
            "repeat": args.repeat.max(1),
            "samplers": rows,
        });
        outln!("{v}")?;
    }
    Ok(())
}
