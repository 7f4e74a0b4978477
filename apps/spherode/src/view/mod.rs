//! `spherode view`: an interactive window onto a live simulation (a pipeline, or several
//! `--vary` variants side by side), a run's snapshots, or one point cloud, drawn with the
//! same renderers as the PNG frames.

mod app;
mod canvas;
mod command;
mod display;
mod events;
mod frame;
mod keys;
mod layout;
mod live;
mod orbit;
mod overlay;
mod painter;
mod reach;
mod recording;
mod screenshot;
mod snapshot;
mod source;
mod surface;
mod text;
mod window;
mod worker;

use crate::compare::variants;
use crate::pipeline_input::load_checked;
use anyhow::Context;
use spherode_core::pipeline::StageSpec;
use spherode_core::Registry;
use std::path::{Path, PathBuf};

/// Arguments of `spherode view`.
#[derive(clap::Args)]
pub struct ViewArgs {
    /// A pipeline (.ron: simulated live in the window), a PLY point cloud, or a run's output
    /// folder (plays its particles/*.ply).
    pub path: PathBuf,
    /// Override a pipeline key (repeatable), as `run` takes it.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Variants side by side (as `compare` takes it; up to four views in all).
    #[arg(long = "vary", value_name = "KEY=V1,V2,...")]
    pub vary: Vec<String>,
    /// Scripted mode: draw this many frames (the simulation advancing), save `--screenshot`
    /// and its sidecar, print one line, exit (0, or 1 when a variant blew up).
    #[arg(long)]
    pub frames: Option<u64>,
    /// Where the scripted mode saves its last frame (PNG, with a JSON sidecar of the
    /// figures); also where `s` saves.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Scripted mode: also record every frame into a video at 30 frames/s: OUT.gif is an
    /// animated GIF, any other name goes through ffmpeg (an animated GIF beside it, with
    /// `.gif`, where ffmpeg is not installed).
    #[arg(long, value_name = "OUT")]
    pub video: Option<PathBuf>,
    /// Keys pressed in scripted mode, one per frame from the first (those left at the last
    /// frame are pressed before it): `space . r c b s home backspace esc`, `-` for none, and
    /// `:set KEY=VALUE` lines, comma-separated (`--keys "r,c"`, `--keys "-,-,:set sph.viscosity=0.02"`).
    #[arg(long, default_value = "", allow_hyphen_values = true)]
    pub keys: String,
    /// Scripted lockstep: every frame waits for this many more steps of the first variant
    /// (the others step to its time), so the picture does not depend on the machine's speed.
    #[arg(long)]
    pub steps_per_frame: Option<u64>,
    /// Threads the simulation steps with (default: every core but one, so the window keeps
    /// one).
    #[arg(long)]
    pub sim_threads: Option<usize>,
    /// Window width (pixels).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Window height (pixels).
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Renderer for clouds and runs (kind `renderer`); a pipeline's own `render.renderer`
    /// is used for live views.
    #[arg(long, default_value = "splat")]
    pub renderer: String,
    /// Playback rate for runs (frames per second).
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
}

/// The most views one window splits into.
const MAX_VIEWS: usize = 4;

/// Opens the window; returns when it is closed.
pub fn run(args: &ViewArgs, reg: &mut Registry) -> anyhow::Result<()> {
    if is_pipeline(&args.path) {
        return live(args, reg);
    }
    if !args.vary.is_empty() || !args.sets.is_empty() || args.frames.is_some() {
        anyhow::bail!(
            "{}: --set, --vary and --frames need a pipeline (.ron); a cloud or a run folder is played as it is",
            args.path.display()
        );
    }
    let source = source::Source::open(&args.path)?;
    display::require()?;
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

fn is_pipeline(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ron"))
}

/// `spherode view PIPELINE.ron`: every variant resolved first (a typo fails before a window
/// opens), then the window.
fn live(args: &ViewArgs, reg: &mut Registry) -> anyhow::Result<()> {
    let keys = keys::parse_script(&args.keys)?;
    if !keys.is_empty() && args.frames.is_none() {
        anyhow::bail!("--keys scripts a run: give --frames N too");
    }
    if args.video.is_some() && args.frames.is_none() {
        anyhow::bail!("--video records the scripted mode: give --frames N too");
    }
    if args.steps_per_frame.is_some() && args.frames.is_none() {
        anyhow::bail!("--steps-per-frame paces the scripted mode: give --frames N too");
    }
    if args.frames == Some(0) {
        anyhow::bail!("--frames must be at least 1");
    }
    let axes = variants::parse_axes(&args.vary)?;
    let combos = variants::combinations(&axes);
    if combos.len() > MAX_VIEWS {
        anyhow::bail!(
            "--vary makes {} variants; a window shows at most {MAX_VIEWS}",
            combos.len()
        );
    }
    let mut views = Vec::with_capacity(combos.len());
    for combo in &combos {
        let mut sets = args.sets.clone();
        sets.extend(combo.iter().map(|(k, v)| format!("{k}={v}")));
        let label = (!combo.is_empty()).then(|| variants::label(combo));
        let pipeline = load_checked(&args.path, &sets, reg).with_context(|| match &label {
            Some(l) => format!("variant {l}"),
            None => format!("{}", args.path.display()),
        })?;
        views.push(live::Variant { label, pipeline });
    }
    display::require()?;
    let opts = live::Options {
        width: args.width,
        height: args.height,
        frames: args.frames,
        screenshot: args.screenshot.clone(),
        video: args.video.clone(),
        keys,
        steps_per_frame: args.steps_per_frame,
        sim_threads: args.sim_threads,
    };
    live::show(views, reg, opts)
}
