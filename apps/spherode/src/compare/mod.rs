//! `spherode compare`: every combination of `--vary` values on the same scene and seed,
//! timed per phase and checked against the first variant (and reference data where the
//! scene has some), written as `summary.csv` and `report.md`.

mod measure;
mod report;
mod variants;

use crate::pipeline_input::load_checked;
use crate::progress;
use anyhow::Context;
use spherode_core::Registry;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

pub use measure::VariantResult;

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
    /// Solver steps per repeat.
    #[arg(long, default_value_t = 100)]
    pub steps: u64,
    /// Repeats per variant; times are medians over repeats.
    #[arg(long, default_value_t = 3)]
    pub repeat: u32,
    /// Output folder (default: out/<pipeline name>/compare).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs all variants and writes the report; Ctrl-C keeps the rows already finished.
pub fn run(args: &CompareArgs, reg: &mut Registry, quiet: bool) -> anyhow::Result<()> {
    let axes = variants::parse_axes(&args.vary)?;
    let combos = variants::combinations(&axes);
    // Resolve every variant before running any, so a typo fails in a second, not an hour.
    let mut pipelines = Vec::with_capacity(combos.len());
    for combo in &combos {
        let mut sets = args.sets.clone();
        sets.extend(combo.iter().map(|(k, v)| format!("{k}={v}")));
        let p = load_checked(&args.pipeline, &sets, reg)
            .with_context(|| format!("variant {}", variants::label(combo)))?;
        pipelines.push(p);
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&pipelines[0].name).join("compare"));
    std::fs::create_dir_all(&out).with_context(|| format!("{}", out.display()))?;

    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupted.clone();
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let pb = progress::bar(combos.len() as u64, quiet, "{elapsed_precise} [{bar:30}] {pos}/{len} {msg}");
    let mut results: Vec<VariantResult> = Vec::new();
    for (combo, p) in combos.iter().zip(&pipelines) {
        if interrupted.load(Ordering::SeqCst) {
            break;
        }
        let label = variants::label(combo);
        pb.set_message(label.clone());
        let r = measure::measure(p, reg, &label, args.steps, args.repeat, &interrupted)?;
        let Some(r) = r else { break };
        results.push(r);
        let baseline = results[0].clone();
        report::write(&out, &axes, &baseline, &results, args)?;
        pb.inc(1);
    }
    pb.finish_and_clear();
    if results.is_empty() {
        anyhow::bail!("interrupted before the first variant finished");
    }
    if !quiet {
        println!("{}", report::table(&results[0].clone(), &results));
        eprintln!("wrote {}/summary.csv and {}/report.md", out.display(), out.display());
    }
    Ok(())
}
