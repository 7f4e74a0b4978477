//! `spherode sample MESH.obj -n N [--sampler NAME] ... -o OUT.ply`: a mesh to a point cloud.

use crate::out::outln;
use crate::output_path;
use anyhow::Context;
use indicatif::ProgressBar;
use spherode_core::registry::SamplerKind;
use spherode_core::{NormalSource, Registry, SampleRequest};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `spherode sample`.
#[derive(clap::Args, Debug, Clone)]
pub struct SampleArgs {
    /// The OBJ mesh to sample.
    pub mesh: PathBuf,
    /// Points for the surface samplers (alias, cdf, seed_linear, poisson_disk).
    #[arg(short = 'n', long, default_value_t = 100_000)]
    pub count: usize,
    /// Sampler name (kind `sampler`; `spherode stages` lists them).
    #[arg(long, default_value = spherode_sampling::DEFAULT_SAMPLER)]
    pub sampler: String,
    /// The sampler's params as RON, e.g. "(jitter: 0.5)" for volume.
    #[arg(long, default_value = "()")]
    pub params: String,
    /// Seed; the same seed gives the same points on any number of threads.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Normal source for surface samplers: face or vertex.
    #[arg(long, default_value = "face", value_parser = parse_normals)]
    pub normals: NormalSource,
    /// Lattice spacing for the volume sampler (mesh units).
    #[arg(long)]
    pub spacing: Option<f32>,
    /// Write ASCII PLY instead of binary little-endian.
    #[arg(long)]
    pub ascii: bool,
    /// Output PLY file (default: the mesh's name with .ply, in the current directory).
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Print one JSON summary object on stdout instead of the text line.
    #[arg(long)]
    pub json: bool,
    /// Memory and point limits.
    #[command(flatten)]
    pub limits: crate::limits::LimitArgs,
}

fn parse_normals(s: &str) -> Result<NormalSource, String> {
    s.parse()
}

/// Samples `args.mesh`, writes the PLY and prints a one-line summary.
pub fn run(args: &SampleArgs, registry: &Registry, quiet: bool) -> anyhow::Result<()> {
    let output = args.output.clone().unwrap_or_else(|| {
        let stem = args
            .mesh
            .file_stem()
            .map(|s| s.to_os_string())
            .unwrap_or_else(|| "cloud".into());
        PathBuf::from(stem).with_extension("ply")
    });
    output_path::check(&output, &args.mesh)?;
    let params: ron::Value = ron::from_str(&args.params).with_context(|| {
        format!(
            "--params is not RON: {}",
            spherode_core::error::quote(&args.params)
        )
    })?;
    let sampler = registry.create::<SamplerKind>(&args.sampler, &params)?;
    let mesh = spherode_sampling::load_obj(&args.mesh)?;
    let request = SampleRequest {
        count: args.count,
        spacing: args.spacing,
        seed: args.seed,
        normals: args.normals,
    };
    let size = spherode_run::size::cloud_estimate(&mesh, &args.sampler, &request);
    let (what, hint) = match args.spacing {
        Some(d) if args.sampler == "volume" => {
            (format!("--spacing {d}"), spherode_run::size::SPACING_HINT)
        }
        _ => (
            format!("-n {} with {}", args.count, args.sampler),
            spherode_run::size::COUNT_HINT,
        ),
    };
    args.limits.limits().check(&size, &what, hint)?;
    if let Some(w) = spherode_run::size::sample_warning(&args.sampler, &request, &size) {
        eprintln!("warning: {w}");
    }

    // Sampling is one call, so long runs get a spinner rather than a bar.
    let long = args.count >= 2_000_000
        || matches!(
            args.sampler.as_str(),
            "poisson_disk" | "volume" | "seed_linear"
        );
    let spinner = if quiet || !long {
        ProgressBar::hidden()
    } else {
        ProgressBar::new_spinner()
    };
    spinner.set_message(format!(
        "sampling {} with {}",
        args.mesh.display(),
        args.sampler
    ));
    spinner.enable_steady_tick(Duration::from_millis(100));
    let t0 = Instant::now();
    let sampled = sampler.sample(&mesh, &request);
    let secs = t0.elapsed().as_secs_f64();
    spinner.set_message(format!("writing {}", output.display()));
    let sampled = sampled?;
    spherode_export::write_cloud_ply(&output, &sampled.cloud, args.ascii)?;
    spinner.finish_and_clear();

    let r = &sampled.report;
    if args.json {
        let v = serde_json::json!({
            "mesh": args.mesh,
            "sampler": args.sampler,
            "points": sampled.cloud.len(),
            "triangles": mesh.triangles.len(),
            "triangles_used": r.triangles_used,
            "skipped_degenerate": r.skipped,
            "min_distance": r.min_distance,
            "seconds": secs,
            "points_per_second": sampled.cloud.len() as f64 / secs.max(1e-9),
            "output": output,
        });
        outln!("{v}")?;
        return Ok(());
    }
    let min = r
        .min_distance
        .map(|d| format!(", min distance {d:.6}"))
        .unwrap_or_default();
    outln!(
        "{}: {} points with {} from {} triangles ({} used, {} skipped) in {:.3} s ({:.2} M points/s){min}; wrote {}",
        args.mesh.display(),
        sampled.cloud.len(),
        args.sampler,
        mesh.triangles.len(),
        r.triangles_used,
        r.skipped,
        secs,
        sampled.cloud.len() as f64 / secs.max(1e-9) / 1e6,
        output.display()
    )?;
    Ok(())
}
