//! `spherode`: mesh → point cloud → SPH erosion → splat frames, from the command line.

mod bench_render;
mod bench_sample;
mod bench_sph;
mod cmd_plugin;
mod cmd_render;
mod cmd_sample;
mod cmd_stages;
mod cmd_surface;
mod cmd_validate;
mod compare;
mod exit;
mod limits;
mod out;
mod out_dir;
mod output_path;
mod pipeline_input;
mod progress;
mod registry;
mod run;
mod sample_pipeline;
mod view;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// spherode: sample meshes into point clouds, erode them with SPH fluid, render point splats.
#[derive(Parser)]
#[command(name = "spherode", version, about, long_about = None)]
struct Cli {
    /// Silence progress bars.
    #[arg(short, long, global = true)]
    quiet: bool,
    /// Load a plugin library (repeatable); its stages join the registry.
    #[arg(long = "plugin", global = true, value_name = "PATH")]
    plugins: Vec<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List every registered stage implementation by kind (plugins included).
    Stages,
    /// Load a pipeline, resolve its stages, check its physics, and print it resolved.
    Validate(cmd_validate::ValidateArgs),
    /// Run a pipeline: simulate, export snapshots and metrics, render frames.
    Run(run::RunArgs),
    /// Sample a mesh into a point cloud (PLY).
    Sample(cmd_sample::SampleArgs),
    /// Render a PLY point cloud to PNG.
    Render(cmd_render::RenderArgs),
    /// Reconstruct surface meshes (OBJ/PLY) from a run's particle snapshots or one cloud.
    Surface(cmd_surface::SurfaceArgs),
    /// Watch a pipeline simulate live (variants side by side), or look at a run or a cloud.
    View(view::ViewArgs),
    /// Run variants of a pipeline side by side and report speed and accuracy.
    Compare(compare::CompareArgs),
    /// Throughput benchmarks.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Plugin tools: `plugin new NAME --kind KIND` writes a ready-to-build plugin crate.
    #[command(subcommand)]
    Plugin(cmd_plugin::PluginCommand),
}

#[derive(Subcommand)]
enum BenchCommand {
    /// Samples per second for each sampler.
    Sample(bench_sample::BenchSampleArgs),
    /// SPH steps per second, split by phase, for each neighbor search.
    Sph(bench_sph::BenchSphArgs),
    /// Splats per second for each renderer.
    Render(bench_render::BenchRenderArgs),
}

fn main() -> ExitCode {
    // A bug should still read as a message, not a backtrace (unless RUST_BACKTRACE asks).
    if std::env::var_os("RUST_BACKTRACE").is_none() {
        std::panic::set_hook(Box::new(|info| {
            eprintln!("error: internal error in spherode: {info}; please report it");
        }));
    }
    let cli = Cli::parse();
    exit::report(dispatch(cli))
}

fn dispatch(cli: Cli) -> anyhow::Result<()> {
    let quiet = cli.quiet;
    let mut reg = registry::build(&cli.plugins)?;
    match cli.command {
        Command::Stages => cmd_stages::run(&reg),
        Command::Validate(args) => cmd_validate::run(&args, &mut reg),
        Command::Run(args) => run::run(&args, &mut reg, quiet),
        Command::Sample(args) => cmd_sample::run(&args, &reg, quiet),
        Command::Render(args) => cmd_render::run(&args, &reg, quiet),
        Command::Surface(args) => cmd_surface::run(&args, &reg, quiet),
        Command::View(args) => view::run(&args, &mut reg),
        Command::Compare(args) => compare::run(&args, &mut reg, quiet),
        Command::Bench(BenchCommand::Sample(args)) => bench_sample::run(&args, &reg),
        Command::Bench(BenchCommand::Sph(args)) => bench_sph::run(&args, &reg),
        Command::Bench(BenchCommand::Render(args)) => bench_render::run(&args, &reg),
        Command::Plugin(cmd) => cmd_plugin::run(&cmd),
    }
}
