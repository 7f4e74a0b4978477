//! `spherode run`: a pipeline from t = 0 (or a checkpoint) to its end, with outputs on disk.

use crate::checkpoint;
use crate::pipeline_input::load_checked;
use crate::progress;
use crate::sample_pipeline;
use crate::simulation::Simulation;
use anyhow::Context;
use spherode_core::atomic_file::write_bytes_atomic;
use spherode_core::{Phase, Registry};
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
}

/// Runs the pipeline; Ctrl-C writes a checkpoint and stops cleanly.
pub fn run(args: &RunArgs, reg: &mut Registry, quiet: bool) -> anyhow::Result<()> {
    let (pipeline, out, resume) = match &args.resume {
        Some(dir) => {
            let p = load_checked(&dir.join("pipeline.ron"), &args.sets, reg)?;
            let c = checkpoint::load(dir)?;
            (p, dir.clone(), Some(c))
        }
        None => {
            let path = args.pipeline.as_ref().expect("clap requires a pipeline");
            let p = load_checked(path, &args.sets, reg)?;
            let out = args
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from("out").join(&p.name));
            std::fs::create_dir_all(&out).with_context(|| format!("{}", out.display()))?;
            write_bytes_atomic(&out.join("pipeline.ron"), p.to_ron().as_bytes())?;
            (p, out, None)
        }
    };
    if sample_pipeline::is_sample_only(&pipeline) {
        return sample_pipeline::run(&pipeline, reg, &out, quiet);
    }
    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupted.clone();
        // A second handler cannot be installed (compare installs one too); the first stays.
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }

    let setup = Instant::now();
    let mut sim = Simulation::new(pipeline, reg, &out, resume)?;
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
    sim.start()?;
    let duration = sim.pipeline.run.duration;
    let pb = progress::bar(
        1000,
        quiet,
        "{elapsed_precise} [{bar:40}] {percent:>3}% t={msg}",
    );
    let wall = Instant::now();
    let first_step = sim.world.step;
    let result = (|| -> anyhow::Result<bool> {
        while sim.running() {
            if interrupted.load(Ordering::SeqCst) {
                return Ok(false);
            }
            let stats = sim.step()?;
            if sim.world.step % 10 == 0 {
                let steps = (sim.world.step - first_step) as f64;
                pb.set_position((1000.0 * sim.world.time / duration) as u64);
                pb.set_message(format!(
                    "{:.4}s dt={:.2e} vmax={:.2} {:.0} steps/s",
                    sim.world.time,
                    stats.dt,
                    stats.max_speed,
                    steps / wall.elapsed().as_secs_f64().max(1e-9)
                ));
            }
        }
        Ok(true)
    })();
    pb.finish_and_clear();
    let finished = match result {
        Ok(f) => f,
        Err(e) => {
            return Err(e.context(format!(
                "run stopped; frames and metrics written so far are in {}",
                out.display()
            )))
        }
    };
    if !finished {
        sim.save_checkpoint()?;
        eprintln!(
            "interrupted at t = {:.4} s (step {}); checkpoint written. Continue with: spherode run --resume {}",
            sim.world.time,
            sim.world.step,
            out.display()
        );
        return Ok(());
    }
    let steps = sim.world.step - first_step;
    let secs = wall.elapsed().as_secs_f64();
    write_summary(&sim, steps, secs)?;
    if let Some(render) = &sim.pipeline.render {
        if render.video {
            let msg =
                spherode_render::encode_video(&out.join("frames"), sim.pipeline.run.fps, &out)?;
            if !quiet {
                eprintln!("{msg}");
            }
        }
    }
    if !quiet {
        let last = sim.rows.last().copied().unwrap_or_default();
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

fn write_summary(sim: &Simulation, steps: u64, secs: f64) -> anyhow::Result<()> {
    let p = &sim.world.particles;
    let per = |ms: f64| if steps > 0 { ms / steps as f64 } else { 0.0 };
    let t = &sim.times;
    let summary = serde_json::json!({
        "name": sim.pipeline.name,
        "particles": p.len(),
        "fluid": p.count(Phase::Fluid),
        "solid": p.count(Phase::Solid),
        "sediment": p.count(Phase::Sediment),
        "boundary": p.count(Phase::Boundary),
        "steps": sim.world.step,
        "simulated_time": sim.world.time,
        "wall_seconds": secs,
        "steps_per_second": steps as f64 / secs.max(1e-9),
        "ms_per_step": {
            "neighbors": per(t.neighbors),
            "density": per(t.density),
            "forces": per(t.forces),
            "integrate": per(t.integrate),
            "erosion": per(t.erosion),
            "total": per(t.total()),
        },
        "frames": sim.rows.len(),
        "renderer": sim.renderer_name,
        "final": sim.rows.last(),
    });
    let text = serde_json::to_string_pretty(&summary)?;
    write_bytes_atomic(&sim.out_dir().join("summary.json"), text.as_bytes())?;
    Ok(())
}
