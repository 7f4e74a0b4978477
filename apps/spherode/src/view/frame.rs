//! One frame of the live viewer as the painter draws it: what the window thread hands over
//! (the views' snapshots and looks, the camera, the footer), every view rendered into its
//! rectangle, the overlay over them, and the sidecar record of what was shown.
//!
//! A [`FrameJob`] owns everything it needs (snapshots are shared `Arc`s), so it can be drawn
//! on another thread while the window keeps handling input.

use super::canvas::Canvas;
use super::layout;
use super::orbit::Orbit;
use super::overlay::{self, Look};
use super::screenshot::ViewRecord;
use super::snapshot::Snapshot;
use spherode_core::pipeline::{RenderSettings, StageSpec};
use spherode_core::{Aabb, Frame, Image, Registry, Renderer};
use spherode_gpu::sph::DeviceParticles;
use spherode_render::{DeviceLook, GpuSplatRenderer};
use std::collections::HashMap;
use std::sync::Arc;

/// One view of a frame: its variant's label, render settings and latest snapshot.
#[derive(Clone)]
pub struct ViewJob {
    /// The variant's label (`None` for a single view).
    pub label: Option<String>,
    /// How it is drawn.
    pub render: RenderSettings,
    /// What it shows (`None` while the first world is built).
    pub snap: Option<Arc<Snapshot>>,
}

/// Everything one frame needs, taken from the window thread's state at one moment.
#[derive(Clone)]
pub struct FrameJob {
    /// The job's number (increasing), so the window knows which request a frame answers.
    pub id: u64,
    /// The frame's size in pixels (the window surface's at the time of the request).
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The views, in layout order.
    pub views: Vec<ViewJob>,
    /// The shared camera.
    pub orbit: Orbit,
    /// The scene's bounds (the camera's near and far planes follow them).
    pub bounds: Aabb,
    /// The footer: frames presented per second.
    pub fps: f64,
    /// Milliseconds the painter took for the last frame.
    pub paint_ms: f64,
    /// The longest the window thread has spent on one event (ms): how long input could wait.
    pub window_ms_max: f64,
    /// The command line being typed.
    pub typing: Option<String>,
    /// The last notice.
    pub notice: Option<String>,
    /// Replaces "paused" in the state lines when the window paces the steps.
    pub pace: Option<String>,
    /// Frames presented before this one, and seconds since the first (for the sidecar).
    pub frames: u64,
    /// Wall seconds since the first frame.
    pub wall: f64,
    /// Where to save this frame as a screenshot (with its sidecar), if asked.
    pub screenshot: Option<std::path::PathBuf>,
}

/// A drawn frame.
pub struct Painted {
    /// The [`FrameJob::id`] it answers.
    pub id: u64,
    /// The picture, at the job's size.
    pub image: Image,
    /// Every view's label, look and figures (written beside screenshots).
    pub sidecar: serde_json::Value,
    /// A renderer that could not be made and was replaced (say, no adapter for `splat`).
    pub warning: Option<String>,
    /// Milliseconds it took to draw and present.
    pub paint_ms: f64,
    /// Whether it reached the window (false when no surface is attached, or the surface was
    /// out of date: the window should ask again).
    pub presented: bool,
    /// The screenshot written, when the job asked for one.
    pub saved: Option<std::path::PathBuf>,
}

/// The renderers by name, each created on first use through the registry (with the CPU
/// fallback when a GPU one cannot start), kept between frames.
pub struct Renderers<'r> {
    reg: &'r Registry,
    made: HashMap<String, Box<dyn Renderer>>,
}

impl<'r> Renderers<'r> {
    /// An empty cache over `reg`.
    pub fn new(reg: &'r Registry) -> Renderers<'r> {
        Renderers {
            reg,
            made: HashMap::new(),
        }
    }

    fn get(
        &mut self,
        spec: &StageSpec,
        warning: &mut Option<String>,
    ) -> anyhow::Result<&mut Box<dyn Renderer>> {
        if !self.made.contains_key(&spec.kind) {
            let (r, w) = spherode_render::renderer_with_fallback(self.reg, spec)?;
            if w.is_some() {
                *warning = w;
            }
            self.made.insert(spec.kind.clone(), r);
        }
        self.made
            .get_mut(&spec.kind)
            .ok_or_else(|| anyhow::anyhow!("renderer {} vanished", spec.kind))
    }
}

/// Draws `job`: every view rendered into its rectangle, then the overlay's text.
pub fn compose(job: &FrameJob, renderers: &mut Renderers) -> anyhow::Result<Painted> {
    let started = std::time::Instant::now();
    let (width, height) = (job.width, job.height);
    let rects = layout::split(job.views.len(), width, height);
    let mut canvas = Canvas::new(width, height, [20, 20, 20]);
    let mut warning = None;
    let mut looks: Vec<(String, String, bool, bool)> = Vec::new();
    for (view, &rect) in job.views.iter().zip(&rects) {
        let settings = &view.render;
        let camera = job.orbit.camera(rect.2, rect.3, &job.bounds);
        let renderer = renderers.get(&settings.renderer, &mut warning)?;
        let name = renderer.name().to_string();
        let (image, on_device) = draw_view(view.snap.as_deref(), settings, &camera, renderer)?;
        match image {
            Some(image) => canvas.blit(&image, rect),
            None => {
                let px = spherode_render::encode_pixel(settings.lighting.background);
                canvas.fill(rect, [px[0], px[1], px[2]]);
            }
        }
        looks.push((
            name,
            settings.color_by.as_str().to_string(),
            settings.show_boundary,
            on_device,
        ));
    }
    let mut panels = Vec::new();
    let mut records = Vec::new();
    for (k, (renderer, colouring, walls, on_device)) in looks.iter().enumerate() {
        let v = &job.views[k];
        let look = Look {
            renderer,
            colouring,
            walls: *walls,
            on_device: *on_device,
            pace: job.pace.clone(),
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
    let notice = warning.as_deref().or(job.notice.as_deref());
    panels.push(overlay::footer_panel(
        (0, 0, width, height),
        (job.fps, job.paint_ms),
        job.typing.as_deref(),
        notice,
    ));
    super::text::draw(&mut canvas.rgb, width, height, &panels);
    let sidecar = serde_json::json!({
        "frames": job.frames + 1,
        "wall_seconds": job.wall,
        "fps": if job.wall > 0.0 { job.frames as f64 / job.wall } else { 0.0 },
        "width": width,
        "height": height,
        "paint_ms": job.paint_ms,
        "window_thread_ms_max": job.window_ms_max,
        "views": records,
    });
    Ok(Painted {
        id: job.id,
        image: canvas.to_image(),
        sidecar,
        warning,
        paint_ms: started.elapsed().as_secs_f64() * 1e3,
        presented: false,
        saved: None,
    })
}

/// One view's picture (`None` when there is nothing to draw yet), and whether it was drawn
/// from the solver's own buffers on the device. A wgpu solver's particles are drawn where they
/// are when the renderer is one of spherode-render's GPU renderers and the look is one the
/// device can reproduce; otherwise they are read back and drawn as any other snapshot.
fn draw_view(
    snap: Option<&Snapshot>,
    settings: &RenderSettings,
    camera: &spherode_core::Camera,
    renderer: &mut Box<dyn Renderer>,
) -> anyhow::Result<(Option<Image>, bool)> {
    let Some(s) = snap.filter(|s| !s.particles.is_empty()) else {
        return Ok((None, false));
    };
    let device = s
        .device
        .as_ref()
        .and_then(|d| d.downcast_ref::<DeviceParticles>());
    let mut host = None;
    if let Some(dp) = device {
        let look = DeviceLook::new(settings, s.spacing, camera.eye);
        let gpu = renderer
            .as_any_mut()
            .and_then(|r| r.downcast_mut::<GpuSplatRenderer>());
        if let (Some(look), Some(gpu)) = (look, gpu) {
            let image = gpu.render_device(dp, &look, camera, &settings.lighting)?;
            return Ok((Some(image), true));
        }
        let mut p = (*s.particles).clone();
        dp.download_into(spherode_gpu::context()?, &mut p)?;
        host = Some(p);
    }
    let frame = Frame {
        index: 0,
        time: s.figures.time,
        steps: s.figures.steps,
        particles: host.as_ref().unwrap_or(&s.particles),
        spacing: s.spacing,
    };
    let splats = spherode_render::splats_from_frame_facing(&frame, settings, camera.eye);
    if splats.is_empty() {
        return Ok((None, false));
    }
    let image = renderer.render(&splats, camera, &settings.lighting)?;
    Ok((Some(image), false))
}
