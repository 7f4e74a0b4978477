//! `spherode surface RUN_DIR|CLOUD.ply`: particles to triangle meshes for Blender and
//! ParaView. A run folder gets a mesh per snapshot (`particles/frame_N.ply` →
//! `surface/frame_N.obj`, or `surface/solid_N.obj` with `--phase solid`); one PLY file gets
//! one mesh.

use crate::out::outln;
use crate::output_path;
use crate::progress::Progress;
use anyhow::Context;
use spherode_core::pipeline::{load_pipeline, SurfaceExport, SurfaceFormat};
use spherode_core::{Pipeline, Registry};
use spherode_surface::{SurfacePhase, SurfaceWriter, WrittenMesh};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `spherode surface`.
#[derive(clap::Args, Debug)]
pub struct SurfaceArgs {
    /// A run folder (every `particles/frame_*.ply` is meshed), or one PLY file: a particle
    /// snapshot (its `--phase` particles are meshed) or a plain point cloud (all its points).
    pub input: PathBuf,
    /// Where meshes go: a folder for a run (default RUN_DIR/surface), a file for one PLY
    /// (default: the input's name with .obj or .ply, beside it).
    #[arg(short = 'o', long)]
    pub output: Option<PathBuf>,
    /// Which particles of a snapshot make the surface: fluid or solid.
    #[arg(long, default_value = "fluid", value_parser = |s: &str| s.parse::<SurfacePhase>())]
    pub phase: SurfacePhase,
    /// Particle spacing (m). Default: the run's `scene.spacing` (its pipeline.ron), else the
    /// median distance between nearest neighbours of the points.
    #[arg(long)]
    pub spacing: Option<f32>,
    /// Reconstructor (kind `surface`; `spherode stages` lists them). Default: the run's
    /// `export.surface.reconstructor`, else splashsurf.
    #[arg(long)]
    pub reconstructor: Option<String>,
    /// The reconstructor's params as RON, e.g. "(cube_size: 0.25, smoothing_iterations: 20)".
    #[arg(long)]
    pub params: Option<String>,
    /// obj or ply. Default: the extension of -o, else the run's export.surface.format, else obj.
    #[arg(long, value_parser = |s: &str| s.parse::<SurfaceFormat>())]
    pub format: Option<SurfaceFormat>,
    /// Print one JSON summary object on stdout instead of the text line.
    #[arg(long)]
    pub json: bool,
}

/// Meshes a run's snapshots or one cloud and prints what was written.
pub fn run(args: &SurfaceArgs, reg: &Registry, quiet: bool) -> anyhow::Result<()> {
    if args.spacing.is_some_and(|d| !(d.is_finite() && d > 0.0)) {
        anyhow::bail!("--spacing must be positive");
    }
    if args.input.is_dir() {
        run_dir(args, reg, quiet)
    } else {
        one_file(args, reg, quiet)
    }
}

/// The pipeline beside a run's outputs, if there is one that loads.
fn run_pipeline(run_dir: &Path) -> Option<Pipeline> {
    let path = run_dir.join(crate::out_dir::PIPELINE_FILE);
    path.is_file().then(|| load_pipeline(&path).ok()).flatten()
}

/// The writer the flags (then the run's `export.surface`) ask for.
fn writer(
    args: &SurfaceArgs,
    reg: &Registry,
    pipeline: Option<&Pipeline>,
    format_hint: Option<SurfaceFormat>,
) -> anyhow::Result<SurfaceWriter> {
    let mut settings: SurfaceExport = pipeline
        .and_then(|p| p.export.surface.clone())
        .unwrap_or_default();
    if let Some(name) = &args.reconstructor {
        if *name != settings.reconstructor.kind {
            settings.reconstructor = spherode_core::pipeline::StageSpec::named(name);
        }
    }
    if let Some(text) = &args.params {
        settings.reconstructor.params =
            ron::from_str(text).with_context(|| format!("--params is not RON: {text}"))?;
    }
    let format = args.format.or(format_hint).unwrap_or(settings.format);
    let reconstructor = reg.create::<spherode_surface::SurfaceKind>(
        &settings.reconstructor.kind,
        &settings.reconstructor.params,
    )?;
    Ok(SurfaceWriter::new(reconstructor, format, vec![args.phase]))
}

fn phase_name(p: SurfacePhase) -> &'static str {
    match p {
        SurfacePhase::Fluid => "fluid",
        SurfacePhase::Solid => "solid",
    }
}

fn run_dir(args: &SurfaceArgs, reg: &Registry, quiet: bool) -> anyhow::Result<()> {
    let frames = spherode_surface::particle_frames(&args.input)?;
    let pipeline = run_pipeline(&args.input);
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| args.input.join(spherode_surface::SURFACE_DIR));
    if out.exists() && !out.is_dir() {
        anyhow::bail!("{}: -o for a run folder must be a folder", out.display());
    }
    let mut w = writer(args, reg, pipeline.as_ref(), None)?;
    let mut spacing = args.spacing.or(pipeline.as_ref().map(|p| p.scene.spacing));
    let t0 = Instant::now();
    let mut written: Vec<WrittenMesh> = Vec::new();
    let mut pb = Progress::new(
        frames.len() as u64,
        quiet,
        "{elapsed_precise} [{bar:30}] {pos}/{len} {msg}",
        "surface",
        true,
    );
    for (index, path) in &frames {
        let particles = spherode_export::read_particles_ply(path)?;
        let phase = args.phase.phase();
        let d = match spacing {
            Some(d) => d,
            None => {
                let d = estimated(&spherode_surface::positions_of(&particles, phase), path)?;
                if !quiet {
                    eprintln!(
                        "spacing {d} (estimated from {}; set it with --spacing)",
                        path.display()
                    );
                }
                *spacing.insert(d)
            }
        };
        let meshes = w
            .write_frame(&particles, d, *index, &out)
            .with_context(|| format!("{}", path.display()))?;
        written.extend(meshes);
        pb.inc(|| format!("frame {index}"));
    }
    pb.finish();
    let secs = t0.elapsed().as_secs_f64();
    summarize(
        args,
        &written,
        frames.len(),
        spacing.unwrap_or(0.0),
        w.name(),
        secs,
        &out,
    )
}

fn estimated(points: &[glam::Vec3], path: &Path) -> anyhow::Result<f32> {
    spherode_surface::estimate_spacing(points).with_context(|| {
        format!(
            "{}: too few distinct points to tell their spacing; give --spacing",
            path.display()
        )
    })
}

fn one_file(args: &SurfaceArgs, reg: &Registry, quiet: bool) -> anyhow::Result<()> {
    let hint = match &args.output {
        Some(o) => match spherode_surface::format_of(o) {
            Some(f) => Some(f),
            None if args.format.is_none() => anyhow::bail!(
                "{}: cannot tell the mesh format from the name; end it in .obj or .ply, or give --format",
                o.display()
            ),
            None => None,
        },
        None => None,
    };
    // A snapshot in RUN/particles/ has its run's pipeline two folders up.
    let pipeline = args
        .input
        .parent()
        .and_then(Path::parent)
        .and_then(run_pipeline);
    let mut w = writer(args, reg, pipeline.as_ref(), hint)?;
    let out = args
        .output
        .clone()
        .unwrap_or_else(|| args.input.with_extension(w.format.extension()));
    output_path::check(&out, &args.input)?;
    let positions = match spherode_export::read_particles_ply(&args.input) {
        Ok(p) => spherode_surface::positions_of(&p, args.phase.phase()),
        // Not a snapshot: a plain cloud, every point of it.
        Err(_) => spherode_export::read_cloud_ply(&args.input)?.positions,
    };
    if positions.is_empty() {
        anyhow::bail!(
            "{}: no {} particles to make a surface of",
            args.input.display(),
            phase_name(args.phase)
        );
    }
    let spacing = match args.spacing.or(pipeline.as_ref().map(|p| p.scene.spacing)) {
        Some(d) => d,
        None => {
            let d = estimated(&positions, &args.input)?;
            if !quiet && !args.json {
                eprintln!("spacing {d} (estimated; set it with --spacing)");
            }
            d
        }
    };
    let t0 = Instant::now();
    let m = w.write_one(&positions, spacing, &out)?;
    let secs = t0.elapsed().as_secs_f64();
    summarize(args, &[m], 1, spacing, w.name(), secs, &out)
}

fn summarize(
    args: &SurfaceArgs,
    written: &[WrittenMesh],
    frames: usize,
    spacing: f32,
    reconstructor: &str,
    secs: f64,
    out: &Path,
) -> anyhow::Result<()> {
    let sum = |f: fn(&WrittenMesh) -> usize| written.iter().map(f).sum::<usize>();
    let reconstruct: f64 = written.iter().map(|m| m.seconds).sum();
    let per_mesh = reconstruct / written.len().max(1) as f64;
    if args.json {
        let v = serde_json::json!({
            "input": args.input,
            "output": out,
            "phase": phase_name(args.phase),
            "reconstructor": reconstructor,
            // As typed (0.01, not 0.009999999776 from widening the f32).
            "spacing": spacing.to_string().parse::<f64>().unwrap_or(spacing as f64),
            "frames": frames,
            "meshes": written.len(),
            "particles": sum(|m| m.particles),
            "vertices": sum(|m| m.vertices),
            "triangles": sum(|m| m.triangles),
            "seconds": secs,
            "reconstruct_seconds_per_mesh": per_mesh,
            "files": written.iter().map(|m| &m.path).collect::<Vec<_>>(),
        });
        outln!("{v}")?;
        return Ok(());
    }
    outln!(
        "{}: {} {} mesh(es) from {} frame(s), {} particles → {} triangles, spacing {spacing}, {:.3} s per mesh ({reconstructor}); wrote {}",
        args.input.display(),
        written.len(),
        phase_name(args.phase),
        frames,
        sum(|m| m.particles),
        sum(|m| m.triangles),
        per_mesh,
        out.display()
    )?;
    Ok(())
}
