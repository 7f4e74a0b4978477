//! `cpu_splat`: a software splat rasterizer, the fallback without a GPU and the reference image.
//!
//! Same geometry as the `splat` shader: every pixel's view ray is intersected with each
//! splat's plane, hits farther than the radius from the centre are dropped, and the nearest
//! hit wins. Splats are projected in parallel, binned into screen tiles, and each band of
//! tiles is rasterized on its own thread with a tile-local depth buffer; shading is deferred to
//! one evaluation per pixel, so overdraw costs only the ray–plane test.

use crate::shading::{encode_pixel, shade, ViewLights};
use crate::validate::check_inputs;
use glam::Vec3;
use rayon::prelude::*;
use spherode_core::{Camera, Image, Lighting, Renderer, Result, SplatCloud};

/// Pixel rows per band; a band is the unit of parallel work and owns its rows of the image.
const BAND: u32 = 16;
/// Pixel columns per tile within a band.
const TILE_W: u32 = 64;

/// The software renderer; keeps its scratch buffers between frames.
#[derive(Debug, Default)]
pub struct CpuSplat {
    projected: Vec<Projected>,
    tile_start: Vec<u32>,
    tile_items: Vec<u32>,
}

/// One splat in view space with its clamped pixel bounds.
///
/// With d = (a, b, −1) a pixel's ray, the hit with the splat's plane is d·t, t = n·c / n·d,
/// so the inverse depth 1/t = (n·d)/(n·c) is affine in (a, b), and "hit within r of c",
/// |t·d − c|² ≤ r², multiplied by (n·d)² is the quadratic form dᵀ M d ≤ 0 with
/// M = AᵀA − r²·n nᵀ, A = (n·c)·I − c nᵀ: the disc's elliptical footprint as a conic. Per
/// pixel the rasterizer then evaluates one quadratic and one affine function, no division.
#[derive(Debug, Clone, Copy, Default)]
struct Projected {
    n: Vec3,
    /// 1/(n·c): turns n·d into inverse depth.
    inv_nc: f32,
    /// Conic coefficients: m00, m11, m22, m01, m02, m12.
    m: [f32; 6],
    x0: u16,
    y0: u16,
    x1: u16,
    y1: u16,
    visible: bool,
}

/// The per-pixel ray: `dir(x, y) = (ax + x·dax, by + y·dby, −1)` in view space, so a hit at
/// parameter t has view depth t.
#[derive(Debug, Clone, Copy)]
struct Rays {
    ax: f32,
    dax: f32,
    by: f32,
    dby: f32,
    near: f32,
    far: f32,
}

impl Rays {
    fn new(camera: &Camera) -> Self {
        let (w, h) = (camera.width as f32, camera.height as f32);
        let th = (camera.fov_y_deg.to_radians() * 0.5).tan();
        let tw = th * w / h;
        // ndc_x = (x + 0.5)/w·2 − 1, ndc_y = 1 − (y + 0.5)/h·2
        Rays {
            ax: tw * (1.0 / w - 1.0),
            dax: tw * 2.0 / w,
            by: th * (1.0 - 1.0 / h),
            dby: -th * 2.0 / h,
            near: camera.near,
            far: camera.far,
        }
    }

    fn dir(&self, x: u32, y: u32) -> Vec3 {
        Vec3::new(
            self.ax + x as f32 * self.dax,
            self.by + y as f32 * self.dby,
            -1.0,
        )
    }

    /// Pixel coordinates of a view-space point in front of the eye.
    fn pixel_of(&self, p: Vec3) -> (f32, f32) {
        let z = -p.z;
        (
            (p.x / z - self.ax) / self.dax,
            (p.y / z - self.by) / self.dby,
        )
    }
}

impl CpuSplat {
    /// A renderer with empty scratch buffers.
    pub fn new() -> Self {
        Self::default()
    }

    fn project(&mut self, splats: &SplatCloud, camera: &Camera, rays: &Rays) {
        let view = camera.view();
        let (w, h) = (camera.width as f32, camera.height as f32);
        let n = splats.len();
        self.projected.resize(n, Projected::default());
        self.projected
            .par_iter_mut()
            .enumerate()
            .with_min_len(4096)
            .for_each(|(i, out)| {
                let c = view.transform_point3(splats.positions[i]);
                let nv = view
                    .transform_vector3(splats.normals[i])
                    .normalize_or(Vec3::Z);
                let r = splats.radii[i];
                *out = Projected::default();
                let depth = -c.z;
                if depth + r < rays.near || depth - r > rays.far {
                    return;
                }
                let d = c.length();
                if d <= r * 1.001 {
                    return; // the eye is inside the splat's bounding sphere
                }
                // Bound the disc by its bounding sphere's silhouette, a cone around the ray to c,
                // cut by the plane through c perpendicular to that ray (what the shaders draw).
                let axis = c / d;
                let helper = if axis.y.abs() > 0.9 { Vec3::X } else { Vec3::Y };
                let u = helper.cross(axis).normalize();
                let v = axis.cross(u);
                let s = r * d / (d * d - r * r).sqrt() * 1.01;
                let (mut x0, mut y0, mut x1, mut y1) = (f32::MAX, f32::MAX, f32::MIN, f32::MIN);
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
                    let q = c + (u * a + v * b) * s;
                    if -q.z <= 1e-6 {
                        // Straddles the eye plane: bound by the whole image.
                        (x0, y0, x1, y1) = (0.0, 0.0, w, h);
                        break;
                    }
                    let (px, py) = rays.pixel_of(q);
                    x0 = x0.min(px);
                    x1 = x1.max(px);
                    y0 = y0.min(py);
                    y1 = y1.max(py);
                }
                // `pixel_of` puts pixel k's centre at k, so the covered pixels are ceil..=floor.
                let xa = x0.ceil().max(0.0);
                let ya = y0.ceil().max(0.0);
                let xb = x1.floor().min(w - 1.0);
                let yb = y1.floor().min(h - 1.0);
                if xa > xb || ya > yb {
                    return;
                }
                let nc = nv.dot(c);
                if nc.abs() < 1e-12 {
                    return; // the plane passes through the eye: seen edge-on, no area
                }
                let a = glam::Mat3::from_diagonal(Vec3::splat(nc)) - outer(c, nv);
                let m = a.transpose() * a - outer(nv, nv) * (r * r);
                *out = Projected {
                    n: nv,
                    inv_nc: 1.0 / nc,
                    m: [
                        m.x_axis.x, m.y_axis.y, m.z_axis.z, m.y_axis.x, m.z_axis.x, m.z_axis.y,
                    ],
                    x0: xa as u16,
                    y0: ya as u16,
                    x1: xb as u16,
                    y1: yb as u16,
                    visible: true,
                };
            });
    }

    /// Counting sort of splat indices into tiles, in splat order (so ties resolve as on the
    /// GPU: the first drawn wins).
    fn bin(&mut self, tiles_x: u32, tiles_y: u32) {
        let nt = (tiles_x * tiles_y) as usize;
        self.tile_start.clear();
        self.tile_start.resize(nt + 1, 0);
        for p in self.projected.iter().filter(|p| p.visible) {
            for ty in p.y0 as u32 / BAND..=p.y1 as u32 / BAND {
                for tx in p.x0 as u32 / TILE_W..=p.x1 as u32 / TILE_W {
                    self.tile_start[(ty * tiles_x + tx) as usize + 1] += 1;
                }
            }
        }
        for t in 0..nt {
            self.tile_start[t + 1] += self.tile_start[t];
        }
        self.tile_items.clear();
        self.tile_items.resize(self.tile_start[nt] as usize, 0);
        let mut fill: Vec<u32> = self.tile_start[..nt].to_vec();
        for (i, p) in self.projected.iter().enumerate().filter(|(_, p)| p.visible) {
            for ty in p.y0 as u32 / BAND..=p.y1 as u32 / BAND {
                for tx in p.x0 as u32 / TILE_W..=p.x1 as u32 / TILE_W {
                    let t = (ty * tiles_x + tx) as usize;
                    self.tile_items[fill[t] as usize] = i as u32;
                    fill[t] += 1;
                }
            }
        }
    }
}

impl Renderer for CpuSplat {
    fn name(&self) -> &str {
        "cpu_splat"
    }

    fn render(
        &mut self,
        splats: &SplatCloud,
        camera: &Camera,
        lighting: &Lighting,
    ) -> Result<Image> {
        check_inputs("cpu_splat", splats, camera)?;
        let (w, h) = (camera.width, camera.height);
        if w > u16::MAX as u32 || h > u16::MAX as u32 {
            return Err(spherode_core::Error::Input(format!(
                "cpu_splat: image size {w}x{h} exceeds 65535 pixels on a side"
            )));
        }
        let rays = Rays::new(camera);
        let lights = ViewLights::new(lighting, &camera.view());
        self.project(splats, camera, &rays);
        let tiles_x = w.div_ceil(TILE_W);
        let tiles_y = h.div_ceil(BAND);
        self.bin(tiles_x, tiles_y);

        let mut image = Image::filled(w, h, encode_pixel(lighting.background))?;
        let (projected, starts, items) = (&self.projected, &self.tile_start, &self.tile_items);
        let colors = &splats.colors;
        let band_bytes = (BAND * w * 4) as usize;
        image
            .rgba
            .par_chunks_mut(band_bytes)
            .enumerate()
            .for_each(|(ty, band)| {
                let rows = (band.len() / (w as usize * 4)) as u32;
                // Inverse view depth of the nearest hit so far (0 = nothing).
                let mut depth = vec![0.0f32; (TILE_W * BAND) as usize];
                let mut winner = vec![u32::MAX; (TILE_W * BAND) as usize];
                for tx in 0..tiles_x {
                    let t = ty * tiles_x as usize + tx as usize;
                    let list = &items[starts[t] as usize..starts[t + 1] as usize];
                    if list.is_empty() {
                        continue;
                    }
                    let ox = tx * TILE_W;
                    let oy = ty as u32 * BAND;
                    let cols = TILE_W.min(w - ox);
                    depth.fill(0.0);
                    winner.fill(u32::MAX);
                    for &i in list {
                        raster(
                            &projected[i as usize],
                            i,
                            &rays,
                            ox,
                            oy,
                            cols,
                            rows,
                            &mut depth,
                            &mut winner,
                        );
                    }
                    for ly in 0..rows {
                        for lx in 0..cols {
                            let k = (ly * TILE_W + lx) as usize;
                            let id = winner[k];
                            if id == u32::MAX {
                                continue;
                            }
                            let p = &projected[id as usize];
                            let hit = rays.dir(ox + lx, oy + ly) / depth[k];
                            let px = encode_pixel(shade(colors[id as usize], p.n, hit, &lights));
                            let o = ((ly * w + ox + lx) * 4) as usize;
                            band[o..o + 4].copy_from_slice(&px);
                        }
                    }
                }
            });
        Ok(image)
    }
}

/// Ray–plane tests of one splat against the pixels of one tile that its bounds cover.
#[allow(clippy::too_many_arguments)]
#[inline]
fn raster(
    p: &Projected,
    id: u32,
    rays: &Rays,
    ox: u32,
    oy: u32,
    cols: u32,
    rows: u32,
    depth: &mut [f32],
    winner: &mut [u32],
) {
    let x0 = (p.x0 as u32).max(ox);
    let x1 = (p.x1 as u32).min(ox + cols - 1);
    let y0 = (p.y0 as u32).max(oy);
    let y1 = (p.y1 as u32).min(oy + rows - 1);
    if x0 > x1 || y0 > y1 {
        return;
    }
    let [m00, m11, m22, m01, m02, m12] = p.m;
    let (inv_far, inv_near) = (1.0 / rays.far, 1.0 / rays.near);
    // Inverse depth w = (n·d)/(n·c) = wx·a + wy·b + w0.
    let (wx, wy, w0) = (p.n.x * p.inv_nc, p.n.y * p.inv_nc, -p.n.z * p.inv_nc);
    for y in y0..=y1 {
        let b = rays.by + y as f32 * rays.dby;
        // dᵀ M d with d = (a, b, −1) = (m00·a + q1)·a + q0
        let q0 = m11 * b * b + m22 - 2.0 * m12 * b;
        let q1 = 2.0 * (m01 * b - m02);
        let wrow = wy * b + w0;
        let row = ((y - oy) * TILE_W) as usize;
        for x in x0..=x1 {
            let a = rays.ax + x as f32 * rays.dax;
            if (m00 * a + q1) * a + q0 > 0.0 {
                continue;
            }
            let w = wx * a + wrow;
            if !(w >= inv_far && w <= inv_near) {
                continue;
            }
            let k = row + (x - ox) as usize;
            if w > depth[k] {
                depth[k] = w;
                winner[k] = id;
            }
        }
    }
}

/// The outer product u vᵀ.
fn outer(u: Vec3, v: Vec3) -> glam::Mat3 {
    glam::Mat3::from_cols(u * v.x, u * v.y, u * v.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_disc(normal: Vec3) -> SplatCloud {
        SplatCloud {
            positions: vec![Vec3::ZERO],
            normals: vec![normal],
            colors: vec![[1.0, 1.0, 1.0]],
            radii: vec![0.5],
        }
    }

    fn camera() -> Camera {
        Camera {
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 40.0,
            width: 64,
            height: 64,
            near: 0.1,
            far: 10.0,
        }
    }

    fn covered(img: &Image, bg: [u8; 4]) -> usize {
        img.rgba.chunks(4).filter(|p| *p != bg).count()
    }

    #[test]
    fn facing_disc_covers_its_projected_area() {
        let img = CpuSplat::new()
            .render(&one_disc(Vec3::Z), &camera(), &Lighting::default())
            .unwrap();
        let bg = encode_pixel(Lighting::default().background);
        // Disc of radius 0.5 at distance 3 with fov 40°: radius in px = 0.5/3 / tan(20°) · 32.
        let r_px = 0.5 / 3.0 / 20f32.to_radians().tan() * 32.0;
        let expect = std::f32::consts::PI * r_px * r_px;
        let got = covered(&img, bg) as f32;
        assert!(
            (got - expect).abs() / expect < 0.05,
            "covered {got}, expected {expect}"
        );
    }

    #[test]
    fn tilted_disc_is_an_ellipse() {
        let tilt = Vec3::new(0.0, 0.866, 0.5); // 60° away from the view axis: area halves
        let img = CpuSplat::new()
            .render(&one_disc(tilt), &camera(), &Lighting::default())
            .unwrap();
        let img0 = CpuSplat::new()
            .render(&one_disc(Vec3::Z), &camera(), &Lighting::default())
            .unwrap();
        let bg = encode_pixel(Lighting::default().background);
        let ratio = covered(&img, bg) as f32 / covered(&img0, bg) as f32;
        assert!((ratio - 0.5).abs() < 0.06, "area ratio {ratio}");
    }

    #[test]
    fn wrong_inputs_are_refused() {
        let mut r = CpuSplat::new();
        let cam = camera();
        let l = Lighting::default();
        let e = r
            .render(&SplatCloud::default(), &cam, &l)
            .unwrap_err()
            .to_string();
        assert!(e.contains("empty"), "{e}");
        let mut bad = one_disc(Vec3::Z);
        bad.positions[0].x = f32::NAN;
        assert!(r
            .render(&bad, &cam, &l)
            .unwrap_err()
            .to_string()
            .contains("non-finite"));
        let zero = Camera { width: 0, ..cam };
        assert!(r
            .render(&one_disc(Vec3::Z), &zero, &l)
            .unwrap_err()
            .to_string()
            .contains("no pixels"));
    }
}
