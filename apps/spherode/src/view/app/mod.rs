//! The live viewer's state on the window thread: the views, the camera, the renderers and
//! the frame loop; what keys do is in `actions.rs`, how a frame is drawn in `compose.rs`,
//! the scripted mode's pacing and ending in `script.rs`.

mod actions;
mod compose;
mod script;

use super::layout::{self, Rect};
use super::live::{Options, Variant};
use super::orbit::Orbit;
use super::screenshot;
use super::snapshot::{Mailbox, Snapshot};
use super::surface::Gfx;
use super::worker::Command;
use spherode_core::pipeline::RenderSettings;
use spherode_core::registry::RendererKind;
use spherode_core::{Aabb, Pipeline, Registry, Renderer};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::time::Instant;

/// The event a simulation thread sends to wake the window (a new snapshot is waiting).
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
pub struct LiveApp<'r> {
    reg: &'r Registry,
    views: Vec<View>,
    renderer_names: Vec<String>,
    renderers: HashMap<String, Box<dyn Renderer>>,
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
    shot_pending: Option<PathBuf>,
    pub(super) gfx: Option<Gfx>,
    error: Option<anyhow::Error>,
    done: bool,
    /// Scripted `--video`: the frames so far (started at the first frame).
    recording: Option<crate::view::recording::Recording>,
}

impl<'r> LiveApp<'r> {
    /// The app over `variants`, talking to their threads through `senders` and `mailboxes`.
    pub fn new(
        variants: &[Variant],
        senders: Vec<Sender<(u64, Command)>>,
        mailboxes: Vec<Arc<Mailbox>>,
        reg: &'r Registry,
        opts: Options,
    ) -> LiveApp<'r> {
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
            reg,
            renderer_names: reg.names::<RendererKind>(),
            views,
            renderers: HashMap::new(),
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
            shot_pending: None,
            gfx: None,
            error: None,
            done: false,
            recording: None,
        }
    }

    /// Ends the simulation threads and returns how the window ended.
    pub fn finish(&mut self) -> anyhow::Result<()> {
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

    /// Draws and presents one frame (in scripted mode: the frame's keys and steps first, and
    /// the screenshot after the last).
    pub(super) fn redraw(&mut self) -> anyhow::Result<()> {
        if self.gfx.is_none() || self.done {
            return Ok(());
        }
        self.script_step()?;
        let mut fresh = false;
        for v in &mut self.views {
            if let Some(s) = v.mailbox.take() {
                v.snap = Some(s);
                fresh = true;
            }
        }
        self.fresh += u64::from(fresh);
        let Some((w, h)) = self.gfx.as_ref().map(Gfx::size) else {
            return Ok(());
        };
        let started = *self.started.get_or_insert_with(Instant::now);
        let (image, sidecar) = self.compose(w, h)?;
        if let (Some(target), true) = (&self.opts.video, self.scripted()) {
            let rec = match self.recording.take() {
                Some(r) => r,
                None => crate::view::recording::Recording::new(target)?,
            };
            let rec = self.recording.insert(rec);
            rec.add(&image)?;
        }
        let presented = match &mut self.gfx {
            Some(g) => g.present(&image)?,
            None => false,
        };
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
        if let Some(path) = self.shot_pending.take() {
            screenshot::save(&path, &image, &sidecar)?;
            self.notice = Some(format!("saved {}", path.display()));
            if !self.scripted() {
                eprintln!("saved {}", path.display());
            }
        }
        if let Some(total) = self.opts.frames {
            if self.frames >= total {
                self.end_script(&image, &sidecar, started)?;
            }
        }
        Ok(())
    }

    /// A view rectangle's height, for panning at the right speed.
    pub(super) fn view_height(&self) -> u32 {
        let (w, h) = self.gfx.as_ref().map_or((1, 1), Gfx::size);
        layout::split(self.views.len(), w, h)
            .first()
            .map_or(h, |r: &Rect| r.3)
    }
}
