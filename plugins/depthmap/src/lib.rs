//! Example plugin `depthmap`: CPU renderers of what a splat cloud looks like to a camera, for
//! debugging scenes and feeding image pipelines.
//!
//! - `depthmap.depth`: each pixel's view depth, near white to far black (normalized over the
//!   depths drawn), background where nothing is.
//! - `depthmap.normals`: the nearest splat's unit normal as RGB = (n + 1)/2.
//!
//! Every splat is projected with the host's view–projection matrix and drawn as a disc of
//! its projected radius with a depth test, one pass over the splats per frame.

use spherode_plugin_abi::{
    declare_plugin, params_are_default, CameraC, LightingC, PluginRenderer, SplatsRef,
};
use std::ffi::CStr;

/// What a pixel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Depth,
    Normals,
}

/// The z-buffer and the normal of the splat nearest at each pixel.
#[derive(Debug, Default)]
struct Buffers {
    depth: Vec<f32>,
    normal: Vec<[f32; 3]>,
}

/// Projects and rasterizes `splats` into `b` (depth = clip w, the distance along the view).
fn rasterize(splats: &SplatsRef<'_>, cam: &CameraC, b: &mut Buffers) {
    let (w, h) = (cam.width as usize, cam.height as usize);
    b.depth.clear();
    b.depth.resize(w * h, f32::INFINITY);
    b.normal.clear();
    b.normal.resize(w * h, [0.0; 3]);
    let m = &cam.view_projection;
    let focal = h as f32 / (2.0 * (cam.fov_y_deg.to_radians() * 0.5).tan());
    for (k, x) in splats.position.iter().enumerate() {
        let clip = |r: usize| m[r] * x[0] + m[4 + r] * x[1] + m[8 + r] * x[2] + m[12 + r];
        let cw = clip(3);
        if cw <= cam.near {
            continue;
        }
        let (nx, ny) = (clip(0) / cw, clip(1) / cw);
        let (px, py) = ((nx * 0.5 + 0.5) * w as f32, (0.5 - ny * 0.5) * h as f32);
        let r = (splats.radius[k] * focal / cw).max(0.5);
        let (x0, x1) = ((px - r).floor().max(0.0), (px + r).ceil().min(w as f32));
        let (y0, y1) = ((py - r).floor().max(0.0), (py + r).ceil().min(h as f32));
        if x0 >= x1 || y0 >= y1 {
            continue;
        }
        for yy in y0 as usize..y1 as usize {
            for xx in x0 as usize..x1 as usize {
                let (dx, dy) = (xx as f32 + 0.5 - px, yy as f32 + 0.5 - py);
                if dx * dx + dy * dy > r * r {
                    continue;
                }
                let i = yy * w + xx;
                if cw < b.depth[i] {
                    b.depth[i] = cw;
                    b.normal[i] = splats.normal[k];
                }
            }
        }
    }
}

/// Writes the buffers as RGBA8 in `mode`.
fn shade(b: &Buffers, mode: Mode, background: [f32; 3], rgba: &mut Vec<u8>) {
    let to8 = |c: f32| (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    let drawn = || b.depth.iter().copied().filter(|d| d.is_finite());
    let lo = drawn().fold(f32::INFINITY, f32::min);
    let hi = drawn().fold(f32::NEG_INFINITY, f32::max);
    let span = (hi - lo).max(f32::MIN_POSITIVE);
    rgba.reserve(b.depth.len() * 4);
    for (d, n) in b.depth.iter().zip(&b.normal) {
        let c = if !d.is_finite() {
            background
        } else if mode == Mode::Depth {
            let g = 1.0 - 0.8 * (d - lo) / span;
            [g; 3]
        } else {
            n.map(|x| 0.5 * (x + 1.0))
        };
        rgba.extend([to8(c[0]), to8(c[1]), to8(c[2]), 255]);
    }
}

/// A renderer of one [`Mode`].
pub struct MapRenderer<const NORMALS: bool> {
    buffers: Buffers,
}

impl<const NORMALS: bool> MapRenderer<NORMALS> {
    fn make(name: &str, params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(MapRenderer {
                buffers: Buffers::default(),
            })
        } else {
            Err(format!("{name} takes no params, got `{params}`"))
        }
    }

    fn draw(
        &mut self,
        splats: &SplatsRef<'_>,
        camera: &CameraC,
        lighting: &LightingC,
        rgba: &mut Vec<u8>,
    ) {
        rasterize(splats, camera, &mut self.buffers);
        let mode = if NORMALS { Mode::Normals } else { Mode::Depth };
        shade(&self.buffers, mode, lighting.background, rgba);
    }
}

/// `depthmap.depth`.
pub type DepthRenderer = MapRenderer<false>;
/// `depthmap.normals`.
pub type NormalRenderer = MapRenderer<true>;

impl PluginRenderer for MapRenderer<false> {
    const NAME: &'static CStr = c"depth";
    const SUMMARY: &'static CStr = c"CPU depth map of the splats, near white (plugin)";
    fn new(params: &str) -> Result<Self, String> {
        Self::make("depthmap.depth", params)
    }
    fn render(
        &mut self,
        splats: &SplatsRef<'_>,
        camera: &CameraC,
        lighting: &LightingC,
        rgba: &mut Vec<u8>,
    ) -> Result<(), String> {
        self.draw(splats, camera, lighting, rgba);
        Ok(())
    }
}

impl PluginRenderer for MapRenderer<true> {
    const NAME: &'static CStr = c"normals";
    const SUMMARY: &'static CStr = c"CPU normal map of the splats, RGB = (n + 1)/2 (plugin)";
    fn new(params: &str) -> Result<Self, String> {
        Self::make("depthmap.normals", params)
    }
    fn render(
        &mut self,
        splats: &SplatsRef<'_>,
        camera: &CameraC,
        lighting: &LightingC,
        rgba: &mut Vec<u8>,
    ) -> Result<(), String> {
        self.draw(splats, camera, lighting, rgba);
        Ok(())
    }
}

declare_plugin! {
    name: "depthmap",
    renderers: [DepthRenderer, NormalRenderer],
}
