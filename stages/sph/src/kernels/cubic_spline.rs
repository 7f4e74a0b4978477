//! Monaghan's cubic B-spline (M4), rescaled so its support is h (it vanishes at r = h,
//! Müller's convention) instead of twice the smoothing length.

use super::{FixedKernel, SphKernel, R_EPS};
use glam::Vec4;
use std::f32::consts::PI;

/// With q = r/h: W = 8/(π h³) · {6(q³ − q²) + 1 for q ≤ ½; 2(1 − q)³ for ½ < q ≤ 1}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSpline {
    h: f32,
    inv_h: f32,
    cw: f32,
}

impl FixedKernel for CubicSpline {
    const NAME: &'static str = "cubic_spline";
    const SUMMARY: &'static str = "Monaghan cubic spline (M4), support h";
    const WGSL: &'static str = r#"
fn kernel_w(r: f32, h: f32) -> f32 {
    let q = r / h;
    let c = 8.0 / (3.14159265 * h * h * h);
    if (q >= 1.0) { return 0.0; }
    if (q <= 0.5) { return c * (6.0 * (q * q * q - q * q) + 1.0); }
    let d = 1.0 - q;
    return c * 2.0 * d * d * d;
}
fn kernel_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {
    let l = length(r);
    let q = l / h;
    if (q >= 1.0 || l <= 1e-6 * h) { return vec3<f32>(0.0); }
    let c = 8.0 / (3.14159265 * h * h * h * h);
    var dw = 0.0;
    if (q <= 0.5) { dw = c * 6.0 * (3.0 * q * q - 2.0 * q); } else { dw = -c * 6.0 * (1.0 - q) * (1.0 - q); }
    return dw / l * r;
}
fn kernel_laplacian_w(r: f32, h: f32) -> f32 {
    let q = max(r / h, 1e-6);
    if (q >= 1.0) { return 0.0; }
    let c = 8.0 / (3.14159265 * h * h * h * h * h);
    if (q <= 0.5) { return c * (72.0 * q - 36.0); }
    return c * 12.0 * (1.0 - q) * (2.0 * q - 1.0) / q;
}
"#;

    fn new(h: f32) -> Self {
        CubicSpline {
            h,
            inv_h: 1.0 / h,
            cw: 8.0 / (PI * h * h * h),
        }
    }
}

impl SphKernel for CubicSpline {
    #[inline]
    fn radius(&self) -> f32 {
        self.h
    }

    #[inline]
    fn w(&self, r: f32, _r2: f32) -> f32 {
        let q = r * self.inv_h;
        if q >= 1.0 {
            0.0
        } else if q <= 0.5 {
            self.cw * (6.0 * (q * q * q - q * q) + 1.0)
        } else {
            let d = 1.0 - q;
            self.cw * 2.0 * d * d * d
        }
    }

    #[inline]
    fn grad_over_r(&self, r: f32) -> f32 {
        let q = r * self.inv_h;
        if q >= 1.0 || r <= R_EPS * self.h {
            return 0.0;
        }
        let dw = if q <= 0.5 {
            6.0 * (3.0 * q * q - 2.0 * q)
        } else {
            -6.0 * (1.0 - q) * (1.0 - q)
        };
        self.cw * self.inv_h * dw / r
    }

    /// Both pieces in every lane, and a select.
    #[inline]
    fn w4(&self, r: Vec4, _r2: Vec4) -> Vec4 {
        let q = r * self.inv_h;
        let d = (Vec4::ONE - q).max(Vec4::ZERO);
        let inner = Vec4::splat(6.0) * (q * q * q - q * q) + Vec4::ONE;
        let outer = Vec4::splat(2.0) * d * d * d;
        Vec4::splat(self.cw) * Vec4::select(q.cmple(Vec4::splat(0.5)), inner, outer)
    }

    /// Both pieces in every lane, and a select.
    #[inline]
    fn grad_over_r4(&self, r: Vec4) -> Vec4 {
        let q = r * self.inv_h;
        let x = (Vec4::ONE - q).max(Vec4::ZERO);
        let inner = Vec4::splat(6.0) * (Vec4::splat(3.0) * q * q - Vec4::splat(2.0) * q);
        let outer = Vec4::splat(-6.0) * x * x;
        let dw = Vec4::select(q.cmple(Vec4::splat(0.5)), inner, outer);
        let r = r.max(Vec4::splat(R_EPS * self.h));
        Vec4::splat(self.cw * self.inv_h) * dw / r
    }

    #[inline]
    fn lap(&self, r: f32) -> f32 {
        let q = (r * self.inv_h).max(R_EPS);
        if q >= 1.0 {
            return 0.0;
        }
        let c = self.cw * self.inv_h * self.inv_h;
        if q <= 0.5 {
            c * (72.0 * q - 36.0)
        } else {
            c * 12.0 * (1.0 - q) * (2.0 * q - 1.0) / q
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_spline_is_a_kernel() {
        for h in [0.05, 1.0] {
            crate::kernels::testing::check(&CubicSpline::new(h), 1e-3, true);
        }
    }
}
