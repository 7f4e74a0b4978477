//! Müller's spiky kernel (eq. 21): its gradient does not vanish at r → 0, so pressure keeps
//! particles from clumping.

use super::{positive, FixedKernel, SphKernel, R_EPS};
use glam::Vec4;
use std::f32::consts::PI;

/// W = 15/(π h⁶) (h − r)³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spiky {
    h: f32,
    cw: f32,
}

impl FixedKernel for Spiky {
    const NAME: &'static str = "spiky";
    const SUMMARY: &'static str = "Müller spiky (eq. 21): pressure gradient";
    const WGSL: &'static str = r#"
fn kernel_w(r: f32, h: f32) -> f32 {
    if (r >= h) { return 0.0; }
    let d = h - r;
    return 15.0 / (3.14159265 * pow(h, 6.0)) * d * d * d;
}
fn kernel_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {
    let l = length(r);
    if (l >= h || l <= 1e-6 * h) { return vec3<f32>(0.0); }
    let d = h - l;
    return -45.0 / (3.14159265 * pow(h, 6.0)) * d * d / l * r;
}
fn kernel_laplacian_w(r: f32, h: f32) -> f32 {
    if (r >= h) { return 0.0; }
    let l = max(r, 1e-6 * h);
    return 90.0 / (3.14159265 * pow(h, 6.0)) * (h - l) * (2.0 * l - h) / l;
}
"#;

    fn new(h: f32) -> Self {
        Spiky {
            h,
            cw: 15.0 / (PI * h.powi(6)),
        }
    }
}

impl SphKernel for Spiky {
    #[inline]
    fn radius(&self) -> f32 {
        self.h
    }

    #[inline]
    fn w(&self, r: f32, _r2: f32) -> f32 {
        let d = self.h - r;
        if d <= 0.0 {
            0.0
        } else {
            self.cw * d * d * d
        }
    }

    #[inline]
    fn grad_over_r(&self, r: f32) -> f32 {
        // Without a branch: zero past h, and at r = 0 (d = 0) the divisor held off zero.
        let x = positive(self.h - r);
        let eps = R_EPS * self.h;
        let r = if r > eps { r } else { eps };
        -3.0 * self.cw * x * x / r
    }

    #[inline]
    fn grad_over_r4(&self, r: Vec4) -> Vec4 {
        let x = (Vec4::splat(self.h) - r).max(Vec4::ZERO);
        let r = r.max(Vec4::splat(R_EPS * self.h));
        Vec4::splat(-3.0 * self.cw) * x * x / r
    }

    #[inline]
    fn lap(&self, r: f32) -> f32 {
        let x = self.h - r;
        if x <= 0.0 {
            0.0
        } else {
            let r = r.max(R_EPS * self.h);
            6.0 * self.cw * x * (2.0 * r - self.h) / r
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spiky_is_a_kernel() {
        for h in [0.05, 1.0] {
            crate::kernels::testing::check(&Spiky::new(h), 1e-3, true);
        }
    }
}
