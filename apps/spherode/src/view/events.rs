//! The live viewer's winit handler: keys (and the command line), mouse orbit, pan and zoom,
//! redraws when a simulation thread has a new snapshot.

use super::app::{LiveApp, Wake};
use super::keys;
use super::surface::Gfx;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalPosition;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::WindowId;

/// The mouse state between events.
#[derive(Default)]
pub struct Mouse {
    cursor: PhysicalPosition<f64>,
    /// Where a drag was last seen and whether it pans (right button or shift).
    drag: Option<(PhysicalPosition<f64>, bool)>,
    modifiers: ModifiersState,
}

/// The app with its mouse state, as winit drives it.
pub struct Handler {
    /// The viewer.
    pub app: LiveApp,
    /// The mouse.
    pub mouse: Mouse,
}

impl Handler {
    fn request_redraw(&self) {
        if let Some(g) = &self.app.gfx {
            g.window.request_redraw();
        }
    }

    fn key(&mut self, event: &KeyEvent) {
        if let Some(line) = &mut self.app.typing {
            match &event.logical_key {
                Key::Named(NamedKey::Enter) => {
                    let line = std::mem::take(line);
                    self.app.typing = None;
                    self.app.act(keys::Action::Command(line));
                }
                Key::Named(NamedKey::Escape) => self.app.typing = None,
                Key::Named(NamedKey::Backspace) => {
                    if line.pop().is_none() {
                        self.app.typing = None;
                    }
                }
                _ => {
                    if let Some(t) = &event.text {
                        line.extend(t.chars().filter(|c| !c.is_control()));
                    }
                }
            }
            return;
        }
        if matches!(&event.logical_key, Key::Character(c) if c.as_str() == ":") {
            self.app.typing = Some(String::new());
            return;
        }
        if let Some(a) = keys::from_key(&event.logical_key) {
            self.app.act(a);
        }
    }
}

impl ApplicationHandler<Wake> for Handler {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.app.gfx.is_none() {
            let (w, h) = self.app.window_size();
            match Gfx::open(event_loop, "spherode view (live)", w, h) {
                Ok(g) => {
                    if let Err(e) = self.app.attach(g) {
                        self.app.fail(e);
                        event_loop.exit();
                    }
                }
                Err(e) => {
                    self.app.fail(e);
                    event_loop.exit();
                }
            }
        }
    }

    fn user_event(&mut self, event_loop: &ActiveEventLoop, _event: Wake) {
        let started = Instant::now();
        // A new snapshot or a finished frame: present what is ready, ask for what is next.
        if let Err(e) = self.app.pump() {
            self.app.fail(e);
        }
        if self.app.done() {
            event_loop.exit();
        }
        self.app.note_busy(started.elapsed().as_secs_f64() * 1e3);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let started = Instant::now();
        self.window_event_timed(event_loop, event);
        self.app.note_busy(started.elapsed().as_secs_f64() * 1e3);
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.app.done() {
            event_loop.exit();
        } else {
            event_loop.set_control_flow(ControlFlow::Wait);
        }
    }
}

impl Handler {
    fn window_event_timed(&mut self, event_loop: &ActiveEventLoop, event: WindowEvent) {
        let mut redraw = true;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                if let Some(g) = &mut self.app.gfx {
                    g.resize(size.width, size.height);
                }
            }
            WindowEvent::RedrawRequested => {
                redraw = false;
                if let Err(e) = self.app.redraw() {
                    self.app.fail(e);
                }
                if self.app.scripted() && !self.app.done() {
                    self.request_redraw();
                }
            }
            WindowEvent::ModifiersChanged(m) => {
                self.mouse.modifiers = m.state();
                redraw = false;
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let pan = match button {
                    MouseButton::Left => self.mouse.modifiers.shift_key(),
                    MouseButton::Right | MouseButton::Middle => true,
                    _ => return,
                };
                self.mouse.drag =
                    (state == ElementState::Pressed).then_some((self.mouse.cursor, pan));
                redraw = false;
            }
            WindowEvent::CursorMoved { position, .. } => {
                self.mouse.cursor = position;
                redraw = false;
                if let Some((from, pan)) = self.mouse.drag {
                    let (dx, dy) = ((position.x - from.x) as f32, (position.y - from.y) as f32);
                    if pan {
                        let h = self.app.view_height();
                        self.app.orbit.pan(dx, dy, h);
                    } else {
                        self.app.orbit.drag(dx, dy);
                    }
                    self.mouse.drag = Some((position, pan));
                    redraw = true;
                }
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.app.orbit.zoom(steps);
            }
            WindowEvent::KeyboardInput {
                event:
                    ref key @ KeyEvent {
                        state: ElementState::Pressed,
                        ..
                    },
                ..
            } => self.key(key),
            _ => redraw = false,
        }
        if self.app.done() {
            event_loop.exit();
        } else if redraw && !self.app.scripted() {
            self.request_redraw();
        }
    }
}
