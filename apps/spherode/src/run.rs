//! `spherode run`: a pipeline from t = 0 (or a checkpoint) to its end, with outputs on disk.

use crate::exit::Interrupted;
use crate::out::outln;
use crate::out_dir;
use crate::pipeline_input::load_checked;
use crate::progress::Progress;
use crate::sample_pipeline;
use anyhow::Context;
use spherode_core::atomic_file::write_bytes_atomic;
use spherode_core::{Phase, Registry};
use spherode_run::{checkpoint, Simulation};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Arguments of `spherode run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The pipeline file (not needed with --resume).
    #[arg(required_unless_present = "resume")]
    pub pipeline: Option<PathBuf>,
    /// Output folder (default: out/<pipeline name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override a key: `--set scene.spacing=0.01` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Continue the run in DIR from its last checkpoint.
    #[arg(long, value_name = "DIR", conflicts_with = "pipeline")]
    pub resume: Option<PathBuf>,
    /// Empty the output folder first when it holds anything other than a run of this same
    /// pipeline (without it such a folder is refused).
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Print the run's summary (what summary.json holds, plus the output folder and whether
    /// it completed) as one JSON object on stdout, also when interrupted.
    #[arg(long)]
    pub json: bool,
    /// Memory and particle limits.
    #[command(flatten)]
    pub limits: crate::limits::LimitArgs,
}

/// Runs the pipeline; Ctrl-C writes a checkpoint and stops with [`Interrupted`] (exit 130).
pub fn run(args: &RunArgs, reg: &mut Registry, quiet: bool) -> anyhow::Result<()> {
    let (pipeline, out, resume) = match &args.resume {
        Some(dir) => {
            // A resumed run continues the same physics: only its length may change.
            for set in &args.sets {
                let key = set.split_once('=').map_or(set.as_str(), |(k, _)| k).trim();
                if !checkpoint::RESUME_KEYS.contains(&key) {
                    anyhow::bail!(
                        "--set {key} with --resume would change the run the checkpoint continues; \
                         only {} may be set on resume (start a new run with --out for anything else)",
                        checkpoint::RESUME_KEYS.join(" and ")
                    );
                }
            }
            let p = load_checked(&dir.join(out_dir::PIPELINE_FILE), &args.sets, reg)?;
            let c = checkpoint::load(dir)?;
            checkpoint::check_pipeline(&c, &p, dir)?;
            crate::limits::check_pipeline(&p, reg, &args.limits.limits())?;
            (p, dir.clone(), Some(c))
        }
        None => {
            let path = args.pipeline.as_ref().expect("clap requires a pipeline");
            let p = load_checked(path, &args.sets, reg)?;
            // Decided before the output folder is made, so a refusal leaves nothing behind.
            crate::limits::check_pipeline(&p, reg, &args.limits.limits())
                .with_context(|| format!("{}", path.display()))?;
            let out = match &args.out {
                Some(dir) => dir.clone(),
                None => out_dir::default_for(&p)?,
            };
            let ron = p.to_ron();
            out_dir::prepare(&out, &ron, path, &p, args.force, quiet)?;
            write_bytes_atomic(&out.join(out_dir::PIPELINE_FILE), ron.as_bytes())?;
            (p, out, None)
        }
    };
    if resume.is_none() {
        for w in size_warnings(&pipeline, reg)? {
            eprintln!("warning: {w}");
        }
    }
    if sample_pipeline::is_sample_only(&pipeline) {
        let summary = sample_pipeline::run(&pipeline, reg, &out, quiet)?;
        if args.json {
            outln!("{}", with_out(summary, &out, true))?;
        }
        return Ok(());
    }
    let interrupted = Arc::new(AtomicBool::new(false));
    let running = Arc::new(AtomicBool::new(false));
    {
        let (flag, running) = (interrupted.clone(), running.clone());
        // A second handler cannot be installed (compare installs one too); the first stays.
        // Before the first step there is nothing to checkpoint: set-up (sampling, building
        // and settling the world) stops at once, leaving only complete files behind (every
        // write is atomic).
        let _ = ctrlc::set_handler(move || {
            if running.load(Ordering::SeqCst) {
                flag.store(true, Ordering::SeqCst);
            } else {
                eprintln!("interrupted during set-up; nothing was simulated");
                std::process::exit(crate::exit::INTERRUPTED.into());
            }
        });
    }

    let setup = Instant::now();
    let mut sim = Simulation::new(pipeline, reg, &out, resume)?;
    running.store(true, Ordering::SeqCst);
    if let Some(w) = &sim.renderer_warning {
        eprintln!("warning: {w}");
    }
    let n = sim.world.particles.len();
    if !quiet {
        let p = &sim.world.particles;
        eprintln!(
            "{}: {} particles ({} fluid, {} solid, {} wall), set up in {:.1} s, output in {}",
            sim.pipeline.name,
            n,
            p.count(Phase::Fluid),
            p.count(Phase::Solid),
            p.count(Phase::Boundary),
            setup.elapsed().as_secs_f64(),
            out.display()
        );
    }
    let duration = sim.pipeline.run.duration;
    let mut pb = Progress::new(
        1000,
        quiet,
        "{elapsed_precise} [{bar:40}] {percent:>3}% {msg}",
        &sim.pipeline.name,
        false,
    );
    let wall = Instant::now();
    let first_step = sim.world.step;
    let result = sim.run(&interrupted, |sim, stats| {
        let done = (1000.0 * sim.world.time / duration) as u64;
        pb.update(done, || {
            let steps = (sim.world.step - first_step) as f64;
            let rate = steps / wall.elapsed().as_secs_f64().max(1e-9);
            // Slow runs (a million particles) still show a rate that moves.
            let digits = if rate < 10.0 { 1 } else { 0 };
            format!(
                "t={:.4}s dt={:.2e} vmax={:.2} {rate:.digits$} steps/s",
                sim.world.time, stats.dt, stats.max_speed,
            )
        });
        Ok(())
    });
    pb.finish();
    let end = result.with_context(|| {
        format!(
            "run stopped; frames and metrics written so far are in {}",
            out.display()
        )
    })?;
    if args.json {
        let summary = sim.summary(end.steps, end.wall_seconds);
        outln!("{}", with_out(summary, &out, end.completed))?;
    }
    if !end.completed {
        return Err(Interrupted(format!(
            "interrupted at t = {:.4} s (step {}); checkpoint written. Continue with: spherode run --resume {}",
            sim.world.time,
            sim.world.step,
            out.display()
        ))
        .into());
    }
    if let (Some(msg), false) = (&end.video, quiet) {
        eprintln!("{msg}");
    }
    if !quiet {
        let last = sim.rows.last().copied().unwrap_or_default();
        let (steps, secs) = (end.steps, end.wall_seconds);
        eprintln!(
            "done: {} steps in {:.1} s ({:.1} steps/s, {:.2} M particle-steps/s), {} frames, eroded {:.2} % of the solid",
            steps,
            secs,
            steps as f64 / secs.max(1e-9),
            steps as f64 * n as f64 / secs.max(1e-9) / 1e6,
            sim.rows.len(),
            100.0 * last.eroded_mass_fraction
        );
    }
    Ok(())
}

/// `summary` with the output folder and whether the run completed, for `--json`.
fn with_out(
    mut summary: serde_json::Value,
    out: &std::path::Path,
    completed: bool,
) -> serde_json::Value {
    if let Some(map) = summary.as_object_mut() {
        map.insert("out".into(), serde_json::json!(out));
        map.insert("completed".into(), serde_json::json!(completed));
    }
    summary
}

/// The size warnings `p` earns before anything is built: its `sample` section's cloud, or its
/// scene's particles (solid meshes are read for their volume).
pub fn size_warnings(p: &spherode_core::Pipeline, reg: &Registry) -> anyhow::Result<Vec<String>> {
    use spherode_run::size;
    let mut out = Vec::new();
    if let Some((kind, request, estimate)) = crate::limits::sample_estimate(p, reg)? {
        out.extend(size::sample_warning(&kind, &request, &estimate));
    } else {
        let estimate = size::scene_estimate(p)?;
        let what = format!("scene.spacing = {}", p.scene.spacing);
        out.extend(estimate.warning(&what, size::SPACING_HINT));
    }
    Ok(out)
}
