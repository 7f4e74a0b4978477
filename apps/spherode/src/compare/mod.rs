//! `spherode compare`: every combination of `--vary` values on the same scene and seed,
//! timed and checked against the first variant (and reference data where the scene has
//! some), written as `summary.csv`, `report.md` and PNG plots.
//!
//! What is measured follows the keys varied: `sample.*` compares samplers on the pipeline's
//! `sample` mesh, `render.*` compares renderers on the pipeline's first frame, anything else
//! runs the simulation.

mod machine;
mod plots;
mod render_variant;
mod report;
mod sample_variant;
mod sim_variant;
pub(crate) mod variants;

use crate::exit::Interrupted;
use crate::out::outln;
use crate::pipeline_input::load_checked;
use crate::progress::Progress;
use anyhow::Context;
use spherode_core::{Image, Registry};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `spherode compare`.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// The pipeline all variants start from.
    pub pipeline: PathBuf,
    /// A key and its values to try: `--vary sph.neighbor_search.kind=hash_grid,sorted_grid`
    /// (repeatable; every combination runs).
    #[arg(long = "vary", value_name = "KEY=V1,V2,...", required = true)]
    pub vary: Vec<String>,
    /// Fixed overrides applied to every variant.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Solver steps per repeat (simulation comparisons).
    #[arg(long, default_value_t = 100)]
    pub steps: u64,
    /// Simulated seconds per repeat instead of a step count (simulation comparisons): every
    /// variant runs to the same time, so variants whose steps differ (an implicit pressure
    /// solver's are ten times WCSPH's) are compared on the same work, wall seconds per
    /// simulated second, and their end states at the same moment.
    #[arg(long, value_name = "SECONDS", conflicts_with = "steps")]
    pub duration: Option<f64>,
    /// Repeats per variant; times are medians over repeats.
    #[arg(long, default_value_t = 3)]
    pub repeat: u32,
    /// Output folder (default: out/<pipeline name>/compare).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the comparison as one JSON object on stdout (every variant with the columns of
    /// summary.csv) instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Size limits, checked for every variant before any runs.
    #[command(flatten)]
    pub limits: crate::limits::LimitArgs,
}

/// What a comparison measures, from the keys it varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Solver variants: time per phase, accuracy of the end state.
    Simulation,
    /// Sampler variants: speed, distance to the mesh, spacing.
    Sampling,
    /// Renderer variants: speed, difference from the first image.
    Rendering,
}

/// What one variant measured; the columns depend on the mode.
#[derive(Debug, Clone)]
pub enum Measured {
    /// A simulation variant.
    Sim(sim_variant::SimResult),
    /// A sampler variant.
    Sample(sample_variant::SampleResult),
    /// A renderer variant.
    Render(render_variant::RenderResult),
}

/// One finished variant.
#[derive(Debug, Clone)]
pub struct VariantResult {
    /// The variant's values, joined.
    pub label: String,
    /// The measurements.
    pub measured: Measured,
    /// The variant's last rendered frame, for the strip.
    pub image: Option<Image>,
}

fn mode_of(axes: &[variants::Axis]) -> anyhow::Result<Mode> {
    let of = |k: &str| {
        if k.starts_with("sample.") {
            Mode::Sampling
        } else if k.starts_with("render.") {
            Mode::Rendering
        } else {
            Mode::Simulation
        }
    };
    let first = of(&axes[0].key);
    if let Some(a) = axes.iter().find(|a| of(&a.key) != first) {
        anyhow::bail!(
            "--vary {} cannot be compared in the same run as --vary {}: vary sample.*, render.* and solver keys in separate comparisons",
            a.key,
            axes[0].key
        );
    }
    Ok(first)
}

/// Runs all variants and writes the report; Ctrl-C keeps the rows already finished.
pub fn run(args: &CompareArgs, reg: &mut Registry, quiet: bool) -> anyhow::Result<()> {
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0) {
            anyhow::bail!("--duration {d}: expected a positive number of simulated seconds");
        }
    }
    let axes = variants::parse_axes(&args.vary)?;
    let mode = mode_of(&axes)?;
    let combos = variants::combinations(&axes);
    // Resolve every variant before running any, so a typo fails in a second, not an hour.
    let mut pipelines = Vec::with_capacity(combos.len());
    for combo in &combos {
        let mut sets = args.sets.clone();
        sets.extend(combo.iter().map(|(k, v)| format!("{k}={v}")));
        let p = load_checked(&args.pipeline, &sets, reg)
            .with_context(|| format!("variant {}", variants::label(combo)))?;
        if mode == Mode::Sampling && p.sample.is_none() {
            anyhow::bail!(
                "{}: varying sample.* needs a `sample` section",
                args.pipeline.display()
            );
        }
        if mode == Mode::Rendering && p.render.is_none() {
            anyhow::bail!(
                "{}: varying render.* needs a `render` section",
                args.pipeline.display()
            );
        }
        // Every variant is checked before the first runs: a spacing that one variant sets
        // is refused up front, not after the others have taken their minutes.
        crate::limits::check_pipeline(&p, reg, &args.limits.limits())
            .with_context(|| format!("variant {}", variants::label(combo)))?;
        pipelines.push(p);
    }
    let out = match &args.out {
        Some(dir) => dir.clone(),
        None => crate::out_dir::default_for(&pipelines[0])?.join("compare"),
    };
    std::fs::create_dir_all(&out).with_context(|| format!("{}", out.display()))?;

    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupted.clone();
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let mut pb = Progress::new(
        combos.len() as u64,
        quiet,
        "{elapsed_precise} [{bar:30}] {pos}/{len} {msg}",
        "compare",
        true,
    );
    let mut results: Vec<VariantResult> = Vec::new();
    for (combo, p) in combos.iter().zip(&pipelines) {
        if interrupted.load(Ordering::SeqCst) {
            break;
        }
        let label = variants::label(combo);
        pb.update(results.len() as u64, || label.clone());
        let r = match mode {
            Mode::Simulation => sim_variant::measure(p, reg, &label, args, &interrupted)?,
            Mode::Sampling => sample_variant::measure(p, reg, &label, args)?,
            Mode::Rendering => render_variant::measure(p, reg, &label, args, results.first())?,
        };
        let Some(r) = r else { break };
        results.push(r);
        report::write(&out, &axes, &results, args)?;
        pb.inc(|| format!("done {label}"));
    }
    pb.finish();
    let stopped = interrupted.load(Ordering::SeqCst);
    if results.is_empty() {
        let msg = "interrupted before the first variant finished";
        if stopped {
            return Err(Interrupted(msg.into()).into());
        }
        anyhow::bail!(msg);
    }
    plots::write(&out, &results)?;
    if args.json {
        outln!("{}", report::json(&out, &axes, &results, args))?;
    } else if !quiet {
        outln!("{}", report::table(&results))?;
    }
    if !quiet {
        eprintln!(
            "wrote summary.csv, report.md and plots to {}",
            out.display()
        );
    }
    if stopped && results.len() < combos.len() {
        return Err(Interrupted(format!(
            "interrupted after {} of {} variants; the report in {} covers those",
            results.len(),
            combos.len(),
            out.display()
        ))
        .into());
    }
    Ok(())
}
