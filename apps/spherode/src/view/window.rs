//! The winit window: events drive an orbit camera and the frame clock; each redraw renders
//! an image and copies it into the window's surface ([`Gfx`]).

use super::orbit::Orbit;
use super::source::Source;
use super::surface::Gfx;
use spherode_core::{Renderer, SplatCloud};
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalPosition;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::WindowId;

/// Runs the event loop until the window closes; errors inside it end the loop and return.
pub fn show(source: Source, renderer: Box<dyn Renderer>, fps: f64) -> anyhow::Result<()> {
    let event_loop = EventLoop::new().map_err(super::display::unavailable)?;
    let orbit = Orbit::fit(&source.bounds, source.settings().fov);
    let mut app = Viewer {
        home: orbit,
        orbit,
        splats: source.splats(0)?,
        source,
        renderer,
        frame: 0,
        playing: false,
        frame_time: Duration::from_secs_f64(1.0 / fps.max(0.1)),
        last_advance: Instant::now(),
        drag_from: None,
        cursor: PhysicalPosition::new(0.0, 0.0),
        gfx: None,
        error: None,
    };
    event_loop.run_app(&mut app)?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Viewer {
    source: Source,
    renderer: Box<dyn Renderer>,
    splats: SplatCloud,
    frame: usize,
    orbit: Orbit,
    home: Orbit,
    playing: bool,
    frame_time: Duration,
    last_advance: Instant,
    drag_from: Option<PhysicalPosition<f64>>,
    cursor: PhysicalPosition<f64>,
    gfx: Option<Gfx>,
    error: Option<anyhow::Error>,
}

impl Viewer {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.error = Some(e);
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        self.gfx = Some(Gfx::open(event_loop, "spherode view", 1280, 720)?);
        self.update_title();
        Ok(())
    }

    fn update_title(&self) {
        if let Some(g) = &self.gfx {
            g.window.set_title(&format!(
                "spherode view — {} ({}/{}){} — {}",
                self.source.name(self.frame),
                self.frame + 1,
                self.source.len(),
                if self.playing { " ▶" } else { "" },
                self.renderer.name()
            ));
        }
    }

    fn redraw(&mut self) -> anyhow::Result<()> {
        let Some(g) = &mut self.gfx else {
            return Ok(());
        };
        let (w, h) = g.size();
        let camera = self.orbit.camera(w, h, &self.source.bounds);
        let image =
            self.renderer
                .render(&self.splats, &camera, &self.source.settings().lighting)?;
        if !g.present(&image)? {
            g.window.request_redraw();
        }
        Ok(())
    }

    fn show_frame(&mut self, k: usize) -> anyhow::Result<()> {
        let k = k % self.source.len();
        if k != self.frame {
            self.splats = self.source.splats(k)?;
            self.frame = k;
        }
        self.update_title();
        self.request_redraw();
        Ok(())
    }

    fn request_redraw(&self) {
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, key: &Key) -> anyhow::Result<()> {
        let n = self.source.len();
        match key {
            Key::Named(NamedKey::Escape) => event_loop.exit(),
            Key::Character(c) if c.as_str() == "q" => event_loop.exit(),
            Key::Named(NamedKey::Space) => {
                self.playing = !self.playing && n > 1;
                self.last_advance = Instant::now();
                self.update_title();
            }
            Key::Named(NamedKey::ArrowRight) => self.show_frame(self.frame + 1)?,
            Key::Named(NamedKey::ArrowLeft) => self.show_frame(self.frame + n - 1)?,
            Key::Named(NamedKey::Home) => self.show_frame(0)?,
            Key::Character(c) if c.as_str() == "r" => {
                self.orbit = self.home;
                self.request_redraw();
            }
            _ => {}
        }
        Ok(())
    }
}

impl ApplicationHandler for Viewer {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_none() {
            if let Err(e) = self.open(event_loop) {
                self.fail(event_loop, e);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let result = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                Ok(())
            }
            WindowEvent::Resized(size) => {
                if let Some(g) = &mut self.gfx {
                    g.resize(size.width, size.height);
                }
                self.request_redraw();
                Ok(())
            }
            WindowEvent::RedrawRequested => self.redraw(),
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => {
                self.drag_from = (state == ElementState::Pressed).then_some(self.cursor);
                Ok(())
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.cursor = position;
                if let Some(from) = self.drag_from {
                    self.orbit
                        .drag((position.x - from.x) as f32, (position.y - from.y) as f32);
                    self.drag_from = Some(position);
                    self.request_redraw();
                }
                Ok(())
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.orbit.zoom(steps);
                self.request_redraw();
                Ok(())
            }
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        logical_key,
                        state: ElementState::Pressed,
                        ..
                    },
                ..
            } => self.key(event_loop, &logical_key),
            _ => Ok(()),
        };
        if let Err(e) = result {
            self.fail(event_loop, e);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if !self.playing {
            event_loop.set_control_flow(ControlFlow::Wait);
            return;
        }
        let due = self.last_advance + self.frame_time;
        if Instant::now() >= due {
            self.last_advance = Instant::now();
            if let Err(e) = self.show_frame(self.frame + 1) {
                self.fail(event_loop, e);
                return;
            }
        }
        event_loop.set_control_flow(ControlFlow::WaitUntil(self.last_advance + self.frame_time));
    }
}
