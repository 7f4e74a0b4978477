//! The window and its wgpu surface, shared by both viewers: the renderers draw into CPU
//! images, and each frame is copied into the surface texture and presented. The live viewer
//! hands the [`Presenter`] to its painter thread, so presenting (which can wait for the
//! device while a wgpu simulation has it busy) never holds up the window thread.

use anyhow::Context;
use spherode_core::Image;
use std::sync::Arc;
use winit::event_loop::ActiveEventLoop;
use winit::window::Window;

/// An open window with a surface configured at its size.
pub struct Gfx {
    /// The window (shared with the surface, which borrows it for its lifetime).
    pub window: Arc<Window>,
    /// The surface, until the live viewer hands it to its painter.
    presenter: Option<Presenter>,
}

/// A window's surface and how it is configured: what presents frames.
pub struct Presenter {
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    bgra: bool,
}

impl Gfx {
    /// Opens a `width` × `height` window titled `title` and a surface that can be copied into.
    pub fn open(
        event_loop: &ActiveEventLoop,
        title: &str,
        width: u32,
        height: u32,
    ) -> anyhow::Result<Gfx> {
        let ctx = spherode_gpu::context().context("the viewer needs a graphics adapter")?;
        let window = Arc::new(
            event_loop.create_window(
                Window::default_attributes()
                    .with_title(title)
                    .with_inner_size(winit::dpi::PhysicalSize::new(width, height)),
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
            wgpu::TextureFormat::Rgba8UnormSrgb,
            wgpu::TextureFormat::Bgra8UnormSrgb,
        ]
        .into_iter()
        .find(|f| caps.formats.contains(f))
        .context("the window surface offers no 8-bit RGBA or BGRA format")?;
        let alpha_mode = *caps
            .alpha_modes
            .first()
            .context("the window surface offers no alpha mode")?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::COPY_DST,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::Fifo,
            desired_maximum_frame_latency: 2,
            alpha_mode,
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
        Ok(Gfx {
            window,
            presenter: Some(Presenter {
                surface,
                config,
                bgra,
            }),
        })
    }

    /// The window's size in pixels, which the next frame should have.
    pub fn size(&self) -> (u32, u32) {
        let s = self.window.inner_size();
        (s.width.max(1), s.height.max(1))
    }

    /// Follows the window to a new size (while this side still presents).
    pub fn resize(&mut self, width: u32, height: u32) {
        if let Some(p) = &mut self.presenter {
            p.resize(width, height);
        }
    }

    /// Copies `image` into the surface and presents it (see [`Presenter::present`]); false
    /// once the surface has been handed away.
    pub fn present(&mut self, image: &Image) -> anyhow::Result<bool> {
        match &mut self.presenter {
            Some(p) => p.present(image),
            None => Ok(false),
        }
    }

    /// Hands the surface over to whoever presents from now on (the live viewer's painter).
    pub fn take_presenter(&mut self) -> Option<Presenter> {
        self.presenter.take()
    }
}

impl Presenter {
    /// The surface's size in pixels, which a frame must match.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Reconfigures the surface at a new size.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.config.width = width.max(1);
        self.config.height = height.max(1);
        if let Ok(ctx) = spherode_gpu::context() {
            self.surface.configure(&ctx.device, &self.config);
        }
    }

    /// Copies `image` (at [`size`](Self::size)) into the surface and presents it; returns
    /// false when the surface was out of date and the frame should be drawn again.
    pub fn present(&mut self, image: &Image) -> anyhow::Result<bool> {
        let (w, h) = self.size();
        if (image.width, image.height) != (w, h) {
            return Ok(false);
        }
        let ctx = spherode_gpu::context()?;
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(&ctx.device, &self.config);
                return Ok(false);
            }
            _ => return Ok(false),
        };
        let pixels = to_surface_bytes(image, self.bgra);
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
        Ok(true)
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
