//! Müller's poly6 kernel (eq. 20): smooth, cheap (needs only r²), used for density and the
//! colour field.

use super::{positive, FixedKernel, SphKernel, R_EPS};
use glam::Vec4;
use std::f32::consts::PI;

/// W = 315/(64π h⁹) (h² − r²)³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly6 {
    h: f32,
    h2: f32,
    cw: f32,
    cg: f32,
}

impl FixedKernel for Poly6 {
    const NAME: &'static str = "poly6";
    const SUMMARY: &'static str = "Müller poly6 (eq. 20): density and colour field";
    const WGSL: &'static str = r#"
fn kernel_w(r: f32, h: f32) -> f32 {
    if (r >= h) { return 0.0; }
    let d = h * h - r * r;
    return 315.0 / (64.0 * 3.14159265 * pow(h, 9.0)) * d * d * d;
}
fn kernel_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {
    let r2 = dot(r, r);
    if (r2 >= h * h) { return vec3<f32>(0.0); }
    let d = h * h - r2;
    return -945.0 / (32.0 * 3.14159265 * pow(h, 9.0)) * d * d * r;
}
fn kernel_laplacian_w(r: f32, h: f32) -> f32 {
    if (r >= h) { return 0.0; }
    let d = h * h - r * r;
    return -945.0 / (32.0 * 3.14159265 * pow(h, 9.0)) * d * (3.0 * h * h - 7.0 * r * r);
}
"#;

    fn new(h: f32) -> Self {
        let h9 = h.powi(9);
        Poly6 {
            h,
            h2: h * h,
            cw: 315.0 / (64.0 * PI * h9),
            cg: -945.0 / (32.0 * PI * h9),
        }
    }
}

impl SphKernel for Poly6 {
    #[inline]
    fn radius(&self) -> f32 {
        self.h
    }

    #[inline]
    fn w(&self, _r: f32, r2: f32) -> f32 {
        let d = positive(self.h2 - r2);
        self.cw * d * d * d
    }

    #[inline]
    fn w4(&self, _r: Vec4, r2: Vec4) -> Vec4 {
        let d = (Vec4::splat(self.h2) - r2).max(Vec4::ZERO);
        Vec4::splat(self.cw) * d * d * d
    }

    #[inline]
    fn grad_over_r(&self, r: f32) -> f32 {
        let x = self.h2 - r * r;
        if x <= 0.0 || r <= R_EPS * self.h {
            0.0
        } else {
            self.cg * x * x
        }
    }

    #[inline]
    fn lap(&self, r: f32) -> f32 {
        let r2 = r * r;
        let x = self.h2 - r2;
        if x <= 0.0 {
            0.0
        } else {
            self.cg * x * (3.0 * self.h2 - 7.0 * r2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poly6_is_a_kernel() {
        for h in [0.05, 1.0] {
            crate::kernels::testing::check(&Poly6::new(h), 1e-3, true);
        }
    }
}
