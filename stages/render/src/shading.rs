//! The shading model every renderer shares, and the sRGB transfer function.
//!
//! The WGSL in `shaders/common.wgsl` is a line-by-line twin of [`shade`], so that `cpu_splat`
//! and the GPU renderers produce the same pixels and can be compared in tests.

use glam::{Mat4, Vec3};
use spherode_core::Lighting;

/// Lights expressed in view space (eye at the origin looking down −z), where shading happens.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewLights {
    /// Unit direction towards the key light, in view space.
    pub key_dir: Vec3,
    /// Key light strength.
    pub key: f32,
    /// Headlight strength.
    pub head: f32,
    /// Ambient term.
    pub ambient: f32,
    /// Specular strength.
    pub specular: f32,
    /// Phong exponent.
    pub shininess: f32,
}

impl ViewLights {
    /// Moves `lighting`'s key light into the view space of `view`.
    pub fn new(lighting: &Lighting, view: &Mat4) -> Self {
        let k = lighting.key_direction.normalize_or(Vec3::Y);
        ViewLights {
            key_dir: view.transform_vector3(k).normalize_or(Vec3::Z),
            key: lighting.key_intensity,
            head: lighting.headlight_intensity,
            ambient: lighting.ambient,
            specular: lighting.specular,
            shininess: lighting.shininess.max(1.0),
        }
    }
}

/// Phong shading of a point `p` (view space) with normal `n` and linear colour `base`: ambient,
/// a key light and a headlight at the eye, plus the key light's specular highlight. Surfaces
/// are two-sided: a normal facing away from the eye is flipped.
pub fn shade(base: [f32; 3], n: Vec3, p: Vec3, l: &ViewLights) -> [f32; 3] {
    let v = (-p).normalize_or(Vec3::Z);
    let mut n = n.normalize_or(v);
    if n.dot(v) < 0.0 {
        n = -n;
    }
    let ndl = n.dot(l.key_dir).max(0.0);
    let ndv = n.dot(v).max(0.0);
    let diffuse = l.ambient + l.key * ndl + l.head * ndv;
    let mut spec = 0.0;
    if ndl > 0.0 {
        let r = reflect(-l.key_dir, n);
        spec = l.specular * l.key * r.dot(v).max(0.0).powf(l.shininess);
    }
    [
        base[0] * diffuse + spec,
        base[1] * diffuse + spec,
        base[2] * diffuse + spec,
    ]
}

fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * n.dot(i) * n
}

/// Linear 0..1 → sRGB-encoded 0..1 (IEC 61966-2-1), as an `Rgba8UnormSrgb` target does.
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// sRGB-encoded 0..1 → linear 0..1; used for 8-bit input colours and by pixel tests.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A linear colour as an opaque sRGB RGBA8 pixel.
pub fn encode_pixel(c: [f32; 3]) -> [u8; 4] {
    let q = |x: f32| (linear_to_srgb(x) * 255.0 + 0.5) as u8;
    [q(c[0]), q(c[1]), q(c[2]), 255]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips() {
        for i in 0..=20 {
            let x = i as f32 / 20.0;
            assert!((srgb_to_linear(linear_to_srgb(x)) - x).abs() < 1e-5);
        }
        assert_eq!(encode_pixel([0.0, 1.0, 0.5]), [0, 255, 188, 255]);
    }

    #[test]
    fn diffuse_follows_n_dot_l_and_is_two_sided() {
        let l = ViewLights {
            key_dir: Vec3::Z,
            key: 1.0,
            head: 0.0,
            ambient: 0.0,
            specular: 0.0,
            shininess: 8.0,
        };
        let p = Vec3::new(0.0, 0.0, -5.0);
        let tilted = Vec3::new(0.6, 0.0, 0.8);
        assert!((shade([1.0; 3], tilted, p, &l)[0] - 0.8).abs() < 1e-6);
        assert!((shade([1.0; 3], -tilted, p, &l)[0] - 0.8).abs() < 1e-6);
        assert_eq!(shade([0.5; 3], Vec3::X, p, &l)[0], 0.0);
    }
}
