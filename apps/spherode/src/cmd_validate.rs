//! `spherode validate`: fail fast on a broken pipeline before a long run.

use crate::out::outln;
use crate::pipeline_input::load_checked;
use anyhow::Context;
use spherode_core::Registry;
use std::path::PathBuf;

/// Arguments of `spherode validate`.
#[derive(clap::Args)]
pub struct ValidateArgs {
    /// The pipeline file.
    pub pipeline: PathBuf,
    /// Override a key: `--set sph.neighbor_search.kind=hash_grid` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Memory and particle limits.
    #[command(flatten)]
    pub limits: crate::limits::LimitArgs,
}

/// Loads, resolves and checks the pipeline, then prints it with every default filled in;
/// warns (stderr) when its scene or its sampling would be very large, as `run` would.
pub fn run(args: &ValidateArgs, reg: &mut Registry) -> anyhow::Result<()> {
    let p = load_checked(&args.pipeline, &args.sets, reg)?;
    let limits = args.limits.limits();
    let estimate = crate::limits::check_pipeline(&p, reg, &limits)
        .with_context(|| format!("{}", args.pipeline.display()))?;
    for w in crate::run::size_warnings(&p, reg)? {
        eprintln!("warning: {w}");
    }
    outln!("{}", p.to_ron())?;
    eprintln!(
        "{}: ok; about {} (limit {})",
        args.pipeline.display(),
        spherode_run::size::describe(&estimate),
        spherode_run::size::format_bytes(limits.max_bytes)
    );
    Ok(())
}
