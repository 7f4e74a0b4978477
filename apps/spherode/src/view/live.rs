//! The live viewer's frame: one simulation thread per variant, a painter thread that draws
//! the frames, the window (input and presenting) on this thread.
//!
//! The threads live in a [`std::thread::scope`], so they borrow the registry and end (after
//! [`Command::Quit`]) before this returns, whatever ended the event loop.

use super::app::{LiveApp, Wake};
use super::events::{Handler, Mouse};
use super::keys::Action;
use super::painter::Painter;
use super::snapshot::Mailbox;
use super::worker::{self, Clock, Command};
use spherode_core::{Pipeline, Registry};
use std::path::PathBuf;
use std::sync::{mpsc, Arc, Mutex};
use winit::event_loop::EventLoop;

/// One variant to show: its pipeline and, in a split view, its label.
pub struct Variant {
    /// `--vary` values joined (`None` for a single view).
    pub label: Option<String>,
    /// The resolved pipeline.
    pub pipeline: Pipeline,
}

/// How the window runs: interactive, or scripted for tests and demos.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Window size (pixels).
    pub width: u32,
    /// Window height (pixels).
    pub height: u32,
    /// Scripted: draw this many frames, save the screenshot, exit.
    pub frames: Option<u64>,
    /// Where the scripted screenshot goes (and `s` saves to, when given).
    pub screenshot: Option<PathBuf>,
    /// Scripted: where the video of every frame goes.
    pub video: Option<PathBuf>,
    /// Key presses applied one per frame (scripted mode).
    pub keys: Vec<Action>,
    /// Scripted lockstep: each frame waits for this many more steps of every variant, so
    /// the picture is the same on every machine; `None` lets the simulation run freely.
    pub steps_per_frame: Option<u64>,
    /// Threads the simulations step with (default: all cores but one, at least one).
    pub sim_threads: Option<usize>,
}

/// Runs the window over `variants` until it is closed (or the script ends).
pub fn show(variants: Vec<Variant>, reg: &Registry, opts: Options) -> anyhow::Result<()> {
    let event_loop = EventLoop::<Wake>::with_user_event()
        .build()
        .map_err(super::display::unavailable)?;
    let proxy = Arc::new(Mutex::new(event_loop.create_proxy()));
    let mailboxes: Vec<Arc<Mailbox>> = variants
        .iter()
        .map(|_| {
            let proxy = proxy.clone();
            Arc::new(Mailbox::new(Box::new(move || {
                if let Ok(p) = proxy.lock() {
                    let _ = p.send_event(Wake);
                }
            })))
        })
        .collect();
    let clock = Clock::new(variants.len());
    let playing = opts.steps_per_frame.is_none();
    // The simulations share a pool that leaves the window (and a software adapter) a core,
    // so drawing keeps pace however heavy the steps are.
    let threads = opts.sim_threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, |n| n.get().saturating_sub(1).max(1))
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .thread_name(|i| format!("spherode-sim-{i}"))
        .build()?;
    std::thread::scope(|scope| {
        let mut senders = Vec::with_capacity(variants.len());
        for (i, v) in variants.iter().enumerate() {
            let (tx, rx) = mpsc::channel::<(u64, Command)>();
            senders.push(tx);
            let (mailbox, clock, pipeline) = (mailboxes[i].clone(), &clock, v.pipeline.clone());
            let pool = &pool;
            scope.spawn(move || worker::run(i, pipeline, reg, pool, rx, &mailbox, clock, playing));
        }
        let wake = proxy.clone();
        let painter = Painter::spawn(
            scope,
            reg,
            Box::new(move || {
                if let Ok(p) = wake.lock() {
                    let _ = p.send_event(Wake);
                }
            }),
        );
        let app = LiveApp::new(&variants, senders, mailboxes.clone(), reg, painter, opts);
        let mut handler = Handler {
            app,
            mouse: Mouse::default(),
        };
        let looped = event_loop.run_app(&mut handler);
        let result = handler.app.finish();
        looped?;
        result
    })
}
