//! The winit window: events drive an orbit camera and the frame clock; each redraw renders
//! an image and copies it into the window's surface.

use super::orbit::Orbit;
use super::source::Source;
use anyhow::Context;
use spherode_core::{Image, Renderer, SplatCloud};
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalPosition;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

/// Runs the event loop until the window closes; errors inside it end the loop and return.
pub fn show(source: Source, renderer: Box<dyn Renderer>, fps: f64) -> anyhow::Result<()> {
    let event_loop = EventLoop::new()
        .context("cannot open a window (no display?); `spherode render` writes PNGs without one")?;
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

struct Gfx {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    bgra: bool,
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
        let ctx = spherode_gpu::context().context("the viewer needs a graphics adapter")?;
        let window = Arc::new(
            event_loop.create_window(
                Window::default_attributes()
                    .with_title("spherode view")
                    .with_inner_size(winit::dpi::LogicalSize::new(1280, 720)),
            )?,
        );
        let surface = ctx
            .instance
            .create_surface(window.clone())
            .context("creating the window surface")?;
        let caps = surface.get_capabilities(&ctx.adapter);
        if !caps.usages.contains(wgpu::TextureUsages::COPY_DST) {
            anyhow::bail!(
                "the window surface on {} cannot be copied into",
                ctx.describe()
            );
        }
        let format = [
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureFormat::Bgra8Unorm,
        ]
        .into_iter()
        .chain([
            wgpu::TextureFormat::Rgba8UnormSrgb,
            wgpu::TextureFormat::Bgra8UnormSrgb,
        ])
        .find(|f| caps.formats.contains(f))
        .context("the window surface offers no 8-bit RGBA or BGRA format")?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::COPY_DST,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        spherode_gpu::checked(ctx, "configuring the window surface", |d| {
            surface.configure(d, &config)
        })?;
        let bgra = matches!(
            format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        self.gfx = Some(Gfx {
            window,
            surface,
            config,
            bgra,
        });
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
        let (w, h) = (g.config.width, g.config.height);
        let camera = self.orbit.camera(w, h, &self.source.bounds);
        let image =
            self.renderer
                .render(&self.splats, &camera, &self.source.settings().lighting)?;
        let ctx = spherode_gpu::context()?;
        let texture = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                g.surface.configure(&ctx.device, &g.config);
                g.window.request_redraw();
                return Ok(());
            }
            _ => return Ok(()),
        };
        let pixels = to_surface_bytes(&image, g.bgra);
        ctx.queue.write_texture(
            texture.texture.as_image_copy(),
            &pixels,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        ctx.queue.present(texture);
        ctx.health()?;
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

/// The image as the surface wants it: tightly packed rows, BGRA swizzled when needed. The
/// surface was configured at the image's size, so rows already match `bytes_per_row`.
fn to_surface_bytes(image: &Image, bgra: bool) -> Vec<u8> {
    let mut px = image.rgba.clone();
    if bgra {
        for p in px.chunks_exact_mut(4) {
            p.swap(0, 2);
        }
    }
    px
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
                if let (Some(g), Ok(ctx)) = (&mut self.gfx, spherode_gpu::context()) {
                    g.config.width = size.width.max(1);
                    g.config.height = size.height.max(1);
                    g.surface.configure(&ctx.device, &g.config);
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
