//! The live viewer's state on the window thread: the views, the camera and the frame loop;
//! what keys do is in `actions.rs`, the scripted mode's pacing and ending in `script.rs`.
//! Frames are drawn and presented by the painter thread (`painter.rs`): this thread only asks
//! for them and takes them back, so input is handled at once however slow a frame is.

mod actions;
mod script;

use super::frame::{FrameJob, Painted, ViewJob};
use super::layout::{self, Rect};
use super::live::{Options, Variant};
use super::orbit::Orbit;
use super::painter::Painter;
use super::snapshot::{Mailbox, Snapshot};
use super::surface::Gfx;
use super::worker::Command;
use spherode_core::pipeline::RenderSettings;
use spherode_core::registry::RendererKind;
use spherode_core::{Aabb, Pipeline, Registry};
use std::path::PathBuf;
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::time::Instant;

/// The event that wakes the window: a simulation thread has a new snapshot, or the painter
/// has finished a frame.
#[derive(Debug, Clone, Copy)]
pub struct Wake;

/// One variant's view.
struct View {
    label: Option<String>,
    /// Render settings live here (keys and `:set render.*` edit them).
    pipeline: Pipeline,
    tx: Sender<(u64, Command)>,
    mailbox: Arc<Mailbox>,
    snap: Option<Arc<Snapshot>>,
    /// The id of the last command sent.
    sent: u64,
}

impl View {
    fn render(&self) -> &RenderSettings {
        self.pipeline
            .render
            .as_ref()
            .expect("views always have render settings")
    }

    fn render_mut(&mut self) -> &mut RenderSettings {
        self.pipeline
            .render
            .get_or_insert_with(RenderSettings::default)
    }
}

/// Everything the window thread holds.
pub struct LiveApp {
    views: Vec<View>,
    renderer_names: Vec<String>,
    painter: Painter,
    /// Something changed since the last frame was asked for.
    dirty: bool,
    /// The id of the next frame asked for.
    next_frame: u64,
    /// The camera all views share.
    pub orbit: Orbit,
    /// Where it started (Home goes back there).
    pub(super) home: Orbit,
    bounds: Aabb,
    playing: bool,
    next_id: u64,
    /// The command line while it is being typed.
    pub(super) typing: Option<String>,
    notice: Option<String>,
    opts: Options,
    keys_applied: usize,
    /// Frames presented.
    pub(super) frames: u64,
    /// Frames that showed a new state of at least one variant.
    fresh: u64,
    started: Option<Instant>,
    last_frame: Option<Instant>,
    fps: f64,
    /// What the painter took for the last frame (ms).
    paint_ms: f64,
    /// The longest the window thread spent on one event (ms), interactive mode.
    window_ms_max: f64,
    /// A screenshot asked for, and the first frame id that may answer it.
    shot_pending: Option<(PathBuf, u64)>,
    pub(super) gfx: Option<Gfx>,
    error: Option<anyhow::Error>,
    done: bool,
    /// Scripted `--video`: the frames so far (started at the first frame).
    recording: Option<crate::view::recording::Recording>,
}

impl LiveApp {
    /// The app over `variants`, talking to their threads through `senders` and `mailboxes`,
    /// its frames drawn by `painter`.
    pub fn new(
        variants: &[Variant],
        senders: Vec<Sender<(u64, Command)>>,
        mailboxes: Vec<Arc<Mailbox>>,
        reg: &Registry,
        painter: Painter,
        opts: Options,
    ) -> LiveApp {
        let views: Vec<View> = variants
            .iter()
            .zip(senders)
            .zip(mailboxes)
            .map(|((v, tx), mailbox)| {
                let mut pipeline = v.pipeline.clone();
                pipeline.render.get_or_insert_with(RenderSettings::default);
                View {
                    label: v.label.clone(),
                    pipeline,
                    tx,
                    mailbox,
                    snap: None,
                    sent: 0,
                }
            })
            .collect();
        let first = &views[0].pipeline;
        let bounds = first.scene.domain;
        let fov = first.render.as_ref().map_or(40.0, |r| r.fov);
        let first_view = layout::split(views.len(), opts.width.max(64), opts.height.max(64))[0];
        let orbit = match first.render.as_ref().and_then(|r| r.camera.map(|c| (c, r))) {
            Some((c, r)) => {
                // A view narrower than the pipeline's frames stands back until it shows as
                // much across.
                let mut o = Orbit::looking(c.eye, c.target, c.fov);
                let framed = r.width.max(1) as f32 / r.height.max(1) as f32;
                let here = first_view.2 as f32 / first_view.3.max(1) as f32;
                o.distance *= (framed / here).max(1.0);
                o
            }
            None => Orbit::fit_view(&bounds, fov, first_view.2, first_view.3),
        };
        LiveApp {
            renderer_names: reg.names::<RendererKind>(),
            views,
            painter,
            dirty: true,
            next_frame: 1,
            orbit,
            home: orbit,
            bounds,
            playing: true,
            next_id: 1,
            typing: None,
            notice: None,
            opts,
            keys_applied: 0,
            frames: 0,
            fresh: 0,
            started: None,
            last_frame: None,
            fps: 0.0,
            paint_ms: 0.0,
            window_ms_max: 0.0,
            shot_pending: None,
            gfx: None,
            error: None,
            done: false,
            recording: None,
        }
    }

    /// Ends the simulation threads and returns how the window ended.
    pub fn finish(&mut self) -> anyhow::Result<()> {
        self.painter.close();
        for v in &mut self.views {
            let _ = v.tx.send((u64::MAX, Command::Quit));
        }
        match self.error.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Records an error that ends the window.
    pub(super) fn fail(&mut self, e: anyhow::Error) {
        if self.error.is_none() {
            self.error = Some(e);
        }
        self.done = true;
    }

    /// True once the window should close.
    pub(super) fn done(&self) -> bool {
        self.done
    }

    /// The window size to open.
    pub(super) fn window_size(&self) -> (u32, u32) {
        (self.opts.width.max(64), self.opts.height.max(64))
    }

    /// True in scripted mode (`--frames`).
    pub(super) fn scripted(&self) -> bool {
        self.opts.frames.is_some()
    }

    /// A redraw was asked for (input changed the picture, or the window was exposed):
    /// interactive, the next frame is asked of the painter as soon as it is free; scripted,
    /// the frame's keys and steps are applied and the frame is drawn and presented now.
    pub(super) fn redraw(&mut self) -> anyhow::Result<()> {
        if self.gfx.is_none() || self.done {
            return Ok(());
        }
        if self.scripted() {
            self.script_step()?;
            let job = self.frame_job();
            let painted = self.painter.paint_now(job)?;
            return self.show(painted);
        }
        self.dirty = true;
        self.pump()
    }

    /// Interactive: takes in a frame the painter has finished (and presented), then asks for
    /// the next one when something changed and the painter is free. Never waits.
    pub(super) fn pump(&mut self) -> anyhow::Result<()> {
        if self.gfx.is_none() || self.done || self.scripted() {
            return Ok(());
        }
        if let Some(painted) = self.painter.poll() {
            self.show(painted?)?;
        }
        if self.views.iter().any(|v| !v.mailbox.is_empty()) {
            self.dirty = true;
        }
        if self.dirty && !self.painter.busy() {
            let job = self.frame_job();
            self.painter.submit(job)?;
            self.dirty = false;
        }
        Ok(())
    }

    /// The next frame's request: the latest snapshots (taken from the mailboxes, which lets
    /// the simulation threads publish again), every view's look, the camera and the footer.
    fn frame_job(&mut self) -> FrameJob {
        let mut fresh = false;
        for v in &mut self.views {
            if let Some(s) = v.mailbox.take() {
                v.snap = Some(s);
                fresh = true;
            }
        }
        self.fresh += u64::from(fresh);
        let (width, height) = self.gfx.as_ref().map_or((1, 1), Gfx::size);
        let started = *self.started.get_or_insert_with(Instant::now);
        let id = self.next_frame;
        self.next_frame += 1;
        let screenshot = match self.shot_pending.take() {
            Some((path, from)) if from <= id => Some(path),
            other => {
                self.shot_pending = other;
                None
            }
        };
        FrameJob {
            id,
            width,
            height,
            views: self
                .views
                .iter()
                .map(|v| ViewJob {
                    label: v.label.clone(),
                    render: v.render().clone(),
                    snap: v.snap.clone(),
                })
                .collect(),
            orbit: self.orbit,
            bounds: self.bounds,
            fps: self.fps,
            paint_ms: self.paint_ms,
            window_ms_max: self.window_ms_max,
            typing: self.typing.clone(),
            notice: self.notice.clone(),
            pace: self.pace(),
            frames: self.frames,
            wall: started.elapsed().as_secs_f64(),
            screenshot,
        }
    }

    /// Takes in a painted (and, by the painter, presented) frame: the video's next frame
    /// (scripted), the frame rate, the screenshot's notice, and the script's end.
    fn show(&mut self, painted: Painted) -> anyhow::Result<()> {
        let Painted {
            image,
            sidecar,
            warning,
            paint_ms,
            presented,
            saved,
            ..
        } = painted;
        self.paint_ms = paint_ms;
        if warning.is_some() {
            self.notice = warning;
        }
        if let (Some(target), true) = (&self.opts.video, self.scripted()) {
            let rec = match self.recording.take() {
                Some(r) => r,
                None => crate::view::recording::Recording::new(target)?,
            };
            let rec = self.recording.insert(rec);
            rec.add(&image)?;
        }
        if !presented {
            // Drawn for a size the window no longer has: draw it again.
            self.dirty = true;
        }
        let now = Instant::now();
        if let Some(prev) = self.last_frame {
            let dt = (now - prev).as_secs_f64().max(1e-6);
            self.fps = if self.fps == 0.0 {
                1.0 / dt
            } else {
                0.9 * self.fps + 0.1 / dt
            };
        }
        self.last_frame = Some(now);
        if presented || self.scripted() {
            self.frames += 1;
        }
        if let Some(path) = saved {
            self.notice = Some(format!("saved {}", path.display()));
            self.dirty = true;
            if !self.scripted() {
                eprintln!("saved {}", path.display());
            }
        }
        if let Some(total) = self.opts.frames {
            if self.frames >= total {
                let started = self.started.unwrap_or(now);
                self.end_script(&image, &sidecar, started)?;
            }
        }
        Ok(())
    }

    /// Opens the window's surface to the painter, which presents every frame from now on.
    pub(super) fn attach(&mut self, mut gfx: Gfx) -> anyhow::Result<()> {
        if let Some(p) = gfx.take_presenter() {
            self.painter.attach(p)?;
        }
        gfx.window.request_redraw();
        self.gfx = Some(gfx);
        Ok(())
    }

    /// What the run's state line says in scripted lockstep (the threads are paused between
    /// the steps each frame asks for).
    pub(super) fn pace(&self) -> Option<String> {
        match self.opts.steps_per_frame {
            Some(k) if self.playing => Some(format!("lockstep, {k} steps a frame")),
            _ => None,
        }
    }

    /// Records that the window thread spent `ms` on one event (interactive mode, where it
    /// never paints: the figure says how long input could have waited).
    pub(super) fn note_busy(&mut self, ms: f64) {
        if !self.scripted() {
            self.window_ms_max = self.window_ms_max.max(ms);
        }
    }

    /// A view rectangle's height, for panning at the right speed.
    pub(super) fn view_height(&self) -> u32 {
        let (w, h) = self.gfx.as_ref().map_or((1, 1), Gfx::size);
        layout::split(self.views.len(), w, h)
            .first()
            .map_or(h, |r: &Rect| r.3)
    }
}
