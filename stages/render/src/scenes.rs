//! Reference scenes shared by the pixel tests, the criterion bench and `spherode bench render`,
//! so every figure and check is about the same, reproducible picture.

use glam::Vec3;
use spherode_core::{Camera, SplatCloud};

/// `n` splats evenly spread over a sphere (Fibonacci lattice), with exact outward normals,
/// one colour, and radius = the lattice spacing √(4πR²/n) so that the discs close the surface.
pub fn fibonacci_sphere(n: usize, center: Vec3, radius: f32, color: [f32; 3]) -> SplatCloud {
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    let spacing = (4.0 * std::f32::consts::PI * radius * radius / n.max(1) as f32).sqrt();
    let mut s = SplatCloud::default();
    for i in 0..n {
        let y = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
        let r = (1.0 - y * y).max(0.0).sqrt();
        let t = golden * i as f32;
        let dir = Vec3::new(r * t.cos(), y, r * t.sin());
        s.positions.push(center + dir * radius);
        s.normals.push(dir);
        s.colors.push(color);
        s.radii.push(spacing);
    }
    s
}

/// A square sheet of `side`² splats in the plane z = `z`, facing +z, spanning
/// [-half, half]² in x and y, each with `color(ix, iy)`; radius = spacing · 0.8 (closes a
/// square lattice, whose covering radius is spacing/√2).
pub fn square_sheet(
    side: usize,
    half: f32,
    z: f32,
    color: impl Fn(usize, usize) -> [f32; 3],
) -> SplatCloud {
    let spacing = 2.0 * half / (side.max(2) - 1) as f32;
    let mut s = SplatCloud::default();
    for iy in 0..side {
        for ix in 0..side {
            s.positions.push(Vec3::new(
                -half + ix as f32 * spacing,
                -half + iy as f32 * spacing,
                z,
            ));
            s.normals.push(Vec3::Z);
            s.colors.push(color(ix, iy));
            s.radii.push(spacing * 0.8);
        }
    }
    s
}

/// A camera on +z at `distance` looking at the origin, with clip planes around a scene of
/// size `extent`.
pub fn front_camera(distance: f32, extent: f32, fov_y_deg: f32, width: u32, height: u32) -> Camera {
    Camera {
        eye: Vec3::new(0.0, 0.0, distance),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_deg,
        width,
        height,
        near: (distance - 2.0 * extent).max(distance * 0.01),
        far: distance + 2.0 * extent,
    }
}

/// The benchmark picture: `n` splats on a unit sphere filling most of a `width`×`height`
/// frame.
pub fn bench_scene(n: usize, width: u32, height: u32) -> (SplatCloud, Camera) {
    let splats = fibonacci_sphere(n, Vec3::ZERO, 1.0, [0.16, 0.45, 0.85]);
    (splats, front_camera(2.9, 1.0, 45.0, width, height))
}
