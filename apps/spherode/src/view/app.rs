//! The live viewer's state on the window thread: the views, the camera, what the keys
//! changed, and how a frame is composed from the latest snapshots.

use super::canvas::Canvas;
use super::keys::Action;
use super::layout::{self, Rect};
use super::live::{Options, Variant};
use super::orbit::Orbit;
use super::overlay::{self, Look};
use super::screenshot::{self, ViewRecord};
use super::snapshot::{Mailbox, RunState, Snapshot};
use super::surface::Gfx;
use super::worker::Command;
use super::{command, reach};
use spherode_core::pipeline::{apply_overrides, ColorBy, RenderSettings, StageSpec};
use spherode_core::registry::RendererKind;
use spherode_core::{Aabb, Frame, Image, Pipeline, Registry, Renderer, SplatCloud};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The event a simulation thread sends to wake the window (a new snapshot is waiting).
#[derive(Debug, Clone, Copy)]
pub struct Wake;

/// How long a scripted frame waits for the simulation before giving up.
const SCRIPT_WAIT: Duration = Duration::from_secs(600);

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

    fn send_all(&mut self, cmd: Command) {
        let id = self.next_id;
        self.next_id += 1;
        for v in &mut self.views {
            if v.tx.send((id, cmd.clone())).is_ok() {
                v.sent = id;
            }
        }
    }

    /// Does what `action` asks.
    pub(super) fn act(&mut self, action: Action) {
        match action {
            Action::TogglePause => {
                self.playing = !self.playing;
                if self.opts.steps_per_frame.is_none() {
                    let cmd = if self.playing {
                        Command::Play
                    } else {
                        Command::Pause
                    };
                    self.send_all(cmd);
                }
            }
            Action::Step => {
                if self.playing {
                    self.act(Action::TogglePause);
                }
                self.send_all(Command::Steps(1));
            }
            Action::NextRenderer => {
                let now = self.views[0].render().renderer.kind.clone();
                let names = &self.renderer_names;
                let k = names.iter().position(|n| *n == now).map_or(0, |k| k + 1);
                if let Some(next) = names.get(k % names.len().max(1)).cloned() {
                    for v in &mut self.views {
                        v.render_mut().renderer = StageSpec::named(&next);
                    }
                }
            }
            Action::NextColouring => {
                let now = self.views[0].render().color_by.as_str();
                let names = ColorBy::NAMES;
                let k = names.iter().position(|n| *n == now).map_or(0, |k| k + 1);
                let next: ColorBy = names[k % names.len()].parse().unwrap_or_default();
                for v in &mut self.views {
                    v.render_mut().color_by = next;
                }
            }
            Action::ToggleWalls => {
                let show = !self.views[0].render().show_boundary;
                for v in &mut self.views {
                    v.render_mut().show_boundary = show;
                }
            }
            Action::Screenshot => {
                self.shot_pending = Some(
                    self.opts
                        .screenshot
                        .clone()
                        .unwrap_or_else(screenshot::next_free_name),
                );
            }
            Action::ResetCamera => self.orbit = self.home,
            Action::Restart => self.send_all(Command::Restart),
            Action::Quit => self.done = true,
            Action::Command(line) => self.run_command(&line),
            Action::Nothing => {}
        }
    }

    fn run_command(&mut self, line: &str) {
        let sets = match command::parse(line) {
            Ok(command::Command::Set(sets)) => sets,
            Err(e) => {
                self.notice = Some(e.to_string());
                return;
            }
        };
        let key_reach = |s: &String| reach::of_sets(std::slice::from_ref(s));
        let mut view_sets = Vec::new();
        let mut run_sets = Vec::new();
        for s in sets {
            match key_reach(&s) {
                Ok(reach::Reach::View) => view_sets.push(s),
                Ok(_) => run_sets.push(s),
                Err(e) => {
                    self.notice = Some(format!("{s}: {e}"));
                    return;
                }
            }
        }
        if !view_sets.is_empty() {
            let mut updated = Vec::with_capacity(self.views.len());
            for v in &self.views {
                match apply_overrides(&v.pipeline, &view_sets) {
                    Ok(p) => updated.push(p),
                    Err(e) => {
                        self.notice = Some(crate::exit::message(&e.into()));
                        return;
                    }
                }
            }
            for (v, p) in self.views.iter_mut().zip(updated) {
                v.pipeline = p;
                v.render_mut();
            }
            self.notice = Some(format!("{}: applied", view_sets.join(" ")));
        }
        if !run_sets.is_empty() {
            self.notice = None;
            self.send_all(Command::Set(run_sets));
        }
    }

    /// Scripted mode, before a frame is drawn: the frame's keys, its steps, and the wait for
    /// every variant to have done them.
    fn script_step(&mut self) -> anyhow::Result<()> {
        let Some(total) = self.opts.frames else {
            return Ok(());
        };
        let last = self.frames + 1 >= total;
        let pending = self.opts.keys.len() - self.keys_applied;
        let n = if last { pending } else { pending.min(1) };
        for _ in 0..n {
            let a = self.opts.keys[self.keys_applied].clone();
            self.keys_applied += 1;
            self.act(a);
        }
        if let (Some(k), true) = (self.opts.steps_per_frame, self.playing) {
            if k > 0 {
                self.send_all(Command::Steps(k));
            }
        }
        for v in &self.views {
            if !v.mailbox.wait_served(v.sent, SCRIPT_WAIT) {
                anyhow::bail!(
                    "the simulation of {} did not answer within {} s",
                    v.label.as_deref().unwrap_or("the view"),
                    SCRIPT_WAIT.as_secs()
                );
            }
        }
        Ok(())
    }

    fn renderer(&mut self, spec: &StageSpec) -> anyhow::Result<&mut Box<dyn Renderer>> {
        if !self.renderers.contains_key(&spec.kind) {
            let (r, warning) = spherode_render::renderer_with_fallback(self.reg, spec)?;
            if let Some(w) = warning {
                self.notice = Some(w);
            }
            self.renderers.insert(spec.kind.clone(), r);
        }
        self.renderers
            .get_mut(&spec.kind)
            .ok_or_else(|| anyhow::anyhow!("renderer {} vanished", spec.kind))
    }

    /// The frame at `width` × `height`: every view rendered into its rectangle, then text.
    fn compose(&mut self, width: u32, height: u32) -> anyhow::Result<(Image, serde_json::Value)> {
        let rects = layout::split(self.views.len(), width, height);
        let mut canvas = Canvas::new(width, height, [20, 20, 20]);
        let mut looks: Vec<(String, String, bool)> = Vec::new();
        for (k, &rect) in rects.iter().enumerate().take(self.views.len()) {
            let settings = self.views[k].render().clone();
            let camera = self.orbit.camera(rect.2, rect.3, &self.bounds);
            let splats = match &self.views[k].snap {
                Some(s) if !s.particles.is_empty() => {
                    let frame = Frame {
                        index: 0,
                        time: s.figures.time,
                        steps: s.figures.steps,
                        particles: &s.particles,
                        spacing: s.spacing,
                    };
                    spherode_render::splats_from_frame_facing(&frame, &settings, camera.eye)
                }
                _ => SplatCloud::default(),
            };
            let renderer = self.renderer(&settings.renderer)?;
            let name = renderer.name().to_string();
            if splats.is_empty() {
                let bg = settings.lighting.background;
                let px = spherode_render::encode_pixel(bg);
                canvas.fill(rect, [px[0], px[1], px[2]]);
            } else {
                let image = renderer.render(&splats, &camera, &settings.lighting)?;
                canvas.blit(&image, rect);
            }
            looks.push((
                name,
                settings.color_by.as_str().to_string(),
                settings.show_boundary,
            ));
        }
        let mut panels = Vec::new();
        let mut records = Vec::new();
        for (k, (renderer, colouring, walls)) in looks.iter().enumerate() {
            let v = &self.views[k];
            let look = Look {
                renderer,
                colouring,
                walls: *walls,
                pace: self.pace(),
            };
            panels.push(overlay::view_panel(
                rects[k],
                v.label.as_deref(),
                v.snap.as_deref(),
                &look,
            ));
            records.push(serde_json::to_value(ViewRecord::new(
                v.label.as_deref(),
                rects[k],
                &look,
                v.snap.as_deref(),
            ))?);
        }
        panels.push(overlay::footer_panel(
            (0, 0, width, height),
            self.fps,
            self.typing.as_deref(),
            self.notice.as_deref(),
        ));
        super::text::draw(&mut canvas.rgb, width, height, &panels);
        let wall = self.started.map_or(0.0, |t| t.elapsed().as_secs_f64());
        let sidecar = serde_json::json!({
            "frames": self.frames + 1,
            "wall_seconds": wall,
            "fps": if wall > 0.0 { self.frames as f64 / wall } else { 0.0 },
            "width": width,
            "height": height,
            "views": records,
        });
        Ok((canvas.to_image(), sidecar))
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

    fn end_script(
        &mut self,
        image: &Image,
        sidecar: &serde_json::Value,
        started: Instant,
    ) -> anyhow::Result<()> {
        self.done = true;
        let wall = started.elapsed().as_secs_f64();
        let mut sidecar = sidecar.clone();
        sidecar["frames"] = self.frames.into();
        sidecar["wall_seconds"] = wall.into();
        let fps = if wall > 0.0 {
            self.frames as f64 / wall
        } else {
            0.0
        };
        sidecar["fps"] = fps.into();
        sidecar["new_states"] = self.fresh.into();
        sidecar["new_states_per_second"] = (self.fresh as f64 / wall.max(1e-9)).into();
        if let Some(path) = &self.opts.screenshot {
            screenshot::save(path, image, &sidecar)?;
        }
        let times: Vec<String> = self
            .views
            .iter()
            .map(|v| match &v.snap {
                Some(s) => format!(
                    "{}t = {:.5} s after {} steps",
                    v.label
                        .as_deref()
                        .map_or(String::new(), |l| format!("{l}: ")),
                    s.figures.time,
                    s.figures.steps
                ),
                None => "no snapshot yet".into(),
            })
            .collect();
        crate::out::outln!(
            "view: {} frames in {:.2} s ({:.1} fps); {}{}",
            self.frames,
            wall,
            fps,
            times.join("; "),
            self.opts
                .screenshot
                .as_ref()
                .map_or(String::new(), |p| format!("; saved {}", p.display()))
        )?;
        if let Some((label, msg)) = self.views.iter().find_map(|v| match v.snap.as_deref() {
            Some(Snapshot {
                state: RunState::Failed(m),
                ..
            }) => Some((v.label.clone(), m.clone())),
            _ => None,
        }) {
            anyhow::bail!(
                "the simulation{} stopped: {msg}",
                label.map_or(String::new(), |l| format!(" of {l}"))
            );
        }
        Ok(())
    }

    /// What the run's state line says in scripted lockstep (the threads are paused between
    /// the steps each frame asks for).
    fn pace(&self) -> Option<String> {
        match self.opts.steps_per_frame {
            Some(k) if self.playing => Some(format!("lockstep, {k} steps a frame")),
            _ => None,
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
