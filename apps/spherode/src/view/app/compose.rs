//! One frame of the live viewer: every view rendered into its rectangle, the overlay drawn
//! over them, and the sidecar record of what was shown.

use super::LiveApp;
use crate::view::canvas::Canvas;
use crate::view::layout;
use crate::view::overlay::{self, Look};
use crate::view::screenshot::ViewRecord;
use spherode_core::pipeline::StageSpec;
use spherode_core::{Frame, Image, Renderer, SplatCloud};

impl LiveApp<'_> {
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
    pub(super) fn compose(
        &mut self,
        width: u32,
        height: u32,
    ) -> anyhow::Result<(Image, serde_json::Value)> {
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
        crate::view::text::draw(&mut canvas.rgb, width, height, &panels);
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

    /// What the run's state line says in scripted lockstep (the threads are paused between
    /// the steps each frame asks for).
    pub(super) fn pace(&self) -> Option<String> {
        match self.opts.steps_per_frame {
            Some(k) if self.playing => Some(format!("lockstep, {k} steps a frame")),
            _ => None,
        }
    }
}
