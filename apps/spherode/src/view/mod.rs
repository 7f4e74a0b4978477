//! `spherode view`: an interactive window onto a point cloud or a run's snapshots, drawn
//! with the same renderers as the PNG frames.

mod orbit;
mod source;
mod window;

use spherode_core::pipeline::StageSpec;
use spherode_core::Registry;
use std::path::PathBuf;

/// Arguments of `spherode view`.
#[derive(clap::Args)]
pub struct ViewArgs {
    /// A PLY point cloud, or a run's output folder (plays its particles/*.ply).
    pub path: PathBuf,
    /// Renderer (kind `renderer`).
    #[arg(long, default_value = "splat")]
    pub renderer: String,
    /// Playback rate for runs (frames per second).
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
}

/// Opens the window; returns when it is closed.
pub fn run(args: &ViewArgs, reg: &Registry) -> anyhow::Result<()> {
    let source = source::Source::open(&args.path)?;
    let (renderer, warning) =
        spherode_render::renderer_with_fallback(reg, &StageSpec::named(&args.renderer))?;
    if let Some(w) = warning {
        eprintln!("warning: {w}");
    }
    eprintln!(
        "{}: {} frame(s). Drag to orbit, scroll to zoom, space to play, ←/→ to step, r to reset, Esc to quit.",
        args.path.display(),
        source.len()
    );
    window::show(source, renderer, args.fps)
}
