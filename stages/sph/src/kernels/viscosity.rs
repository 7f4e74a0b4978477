//! Müller's viscosity kernel (eq. 22): its Laplacian 45/(π h⁶)(h − r) is positive
//! everywhere, so the viscous force only ever damps relative motion.

use super::{positive, FixedKernel, SphKernel, R_EPS};
use glam::Vec4;
use std::f32::consts::PI;

/// W = 15/(2π h³) (−r³/(2h³) + r²/h² + h/(2r) − 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscosityKernel {
    h: f32,
    cw: f32,
    cl: f32,
}

impl FixedKernel for ViscosityKernel {
    const NAME: &'static str = "viscosity";
    const SUMMARY: &'static str = "Müller viscosity kernel (eq. 22): positive Laplacian";
    const WGSL: &'static str = r#"
fn kernel_w(r: f32, h: f32) -> f32 {
    if (r >= h) { return 0.0; }
    let l = max(r, 1e-3 * h);
    return 15.0 / (2.0 * 3.14159265 * h * h * h)
        * (-l * l * l / (2.0 * h * h * h) + l * l / (h * h) + h / (2.0 * l) - 1.0);
}
fn kernel_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {
    let l = length(r);
    if (l >= h || l <= 1e-6 * h) { return vec3<f32>(0.0); }
    return 15.0 / (2.0 * 3.14159265 * h * h * h)
        * (-3.0 * l / (2.0 * h * h * h) + 2.0 / (h * h) - h / (2.0 * l * l * l)) * r;
}
fn kernel_laplacian_w(r: f32, h: f32) -> f32 {
    if (r >= h) { return 0.0; }
    return 45.0 / (3.14159265 * pow(h, 6.0)) * (h - r);
}
"#;

    fn new(h: f32) -> Self {
        ViscosityKernel {
            h,
            cw: 15.0 / (2.0 * PI * h * h * h),
            cl: 45.0 / (PI * h.powi(6)),
        }
    }
}

impl SphKernel for ViscosityKernel {
    #[inline]
    fn radius(&self) -> f32 {
        self.h
    }

    /// Singular as h/(2r) at the origin (integrably so); clamped at r = 10⁻³ h so a
    /// self-contribution stays finite if this kernel is ever used for density.
    #[inline]
    fn w(&self, r: f32, _r2: f32) -> f32 {
        let h = self.h;
        if r >= h {
            return 0.0;
        }
        let r = r.max(1e-3 * h);
        let q = r / h;
        self.cw * (-0.5 * q * q * q + q * q + 0.5 / q - 1.0)
    }

    #[inline]
    fn grad_over_r(&self, r: f32) -> f32 {
        let h = self.h;
        if r >= h || r <= R_EPS * h {
            return 0.0;
        }
        let s = -1.5 * r / (h * h * h) + 2.0 / (h * h) - h / (2.0 * r * r * r);
        self.cw * s
    }

    #[inline]
    fn lap(&self, r: f32) -> f32 {
        self.cl * positive(self.h - r)
    }

    #[inline]
    fn lap4(&self, r: Vec4) -> Vec4 {
        Vec4::splat(self.cl) * (Vec4::splat(self.h) - r).max(Vec4::ZERO)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscosity_kernel_is_a_kernel() {
        for h in [0.05, 1.0] {
            crate::kernels::testing::check(&ViscosityKernel::new(h), 1e-3, true);
        }
    }
}
