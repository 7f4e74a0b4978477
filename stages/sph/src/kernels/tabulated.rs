//! A kernel sampled once into tables: how a plugin kernel (only reachable as a
//! `Box<dyn Kernel>`) runs in the solver's hot loop without a dynamic call per pair.

use super::SphKernel;
use glam::Vec3A;
use spherode_core::Kernel;
use std::borrow::Cow;
use std::sync::Arc;

/// Samples per table; linear interpolation between them keeps the relative error of a smooth
/// kernel near 10⁻⁶.
const SAMPLES: usize = 4096;

/// W(r), dW/dr and ∇²W(r) sampled at `SAMPLES + 1` evenly spaced radii over the support.
#[derive(Debug, Clone)]
pub struct TabulatedKernel {
    name: String,
    h: f32,
    radius: f32,
    inv_dr: f32,
    w: Arc<[f32]>,
    dw: Arc<[f32]>,
    lap: Arc<[f32]>,
}

impl TabulatedKernel {
    /// Samples `kernel` at support radius `h` (its support is `kernel.support()·h`).
    pub fn from_kernel(kernel: &dyn Kernel, h: f32) -> TabulatedKernel {
        let radius = kernel.support().max(1e-6) * h;
        let dr = radius / SAMPLES as f32;
        let mut w = Vec::with_capacity(SAMPLES + 1);
        let mut dw = Vec::with_capacity(SAMPLES + 1);
        let mut lap = Vec::with_capacity(SAMPLES + 1);
        for i in 0..=SAMPLES {
            // Sample the last entry just inside the support, where the kernel is still defined.
            let r = if i == SAMPLES { radius } else { i as f32 * dr };
            let finite = |x: f32| if x.is_finite() { x } else { 0.0 };
            w.push(finite(kernel.w(r, h)));
            dw.push(finite(kernel.grad_w(Vec3A::new(r, 0.0, 0.0), h).x));
            lap.push(finite(kernel.laplacian_w(r, h)));
        }
        // r = 0 has no direction: take the gradient's limit from the next sample.
        dw[0] = 0.0;
        TabulatedKernel {
            name: kernel.name().to_string(),
            h,
            radius,
            inv_dr: 1.0 / dr,
            w: w.into(),
            dw: dw.into(),
            lap: lap.into(),
        }
    }

    /// The support radius h the table was built for.
    pub fn h(&self) -> f32 {
        self.h
    }

    #[inline]
    fn lookup(&self, table: &[f32], r: f32) -> f32 {
        if r >= self.radius {
            return 0.0;
        }
        let x = r * self.inv_dr;
        let i = (x as usize).min(SAMPLES - 1);
        let t = x - i as f32;
        table[i] + (table[i + 1] - table[i]) * t
    }
}

impl SphKernel for TabulatedKernel {
    #[inline]
    fn radius(&self) -> f32 {
        self.radius
    }

    #[inline]
    fn w(&self, r: f32, _r2: f32) -> f32 {
        self.lookup(&self.w, r)
    }

    #[inline]
    fn grad_over_r(&self, r: f32) -> f32 {
        if r <= super::R_EPS * self.h {
            return 0.0;
        }
        self.lookup(&self.dw, r) / r
    }

    #[inline]
    fn lap(&self, r: f32) -> f32 {
        self.lookup(&self.lap, r)
    }
}

/// A tabulated kernel is itself a [`Kernel`] (for its sampled h only; other h rescale r).
impl Kernel for TabulatedKernel {
    fn name(&self) -> &str {
        &self.name
    }

    fn support(&self) -> f32 {
        self.radius / self.h
    }

    fn w(&self, r: f32, h: f32) -> f32 {
        let s = self.h / h;
        SphKernel::w(self, r * s, 0.0) * s * s * s
    }

    fn grad_w(&self, r: Vec3A, h: f32) -> Vec3A {
        let s = self.h / h;
        let rs = r * s;
        self.grad(rs, rs.length()) * (s * s * s * s)
    }

    fn laplacian_w(&self, r: f32, h: f32) -> f32 {
        let s = self.h / h;
        self.lap(r * s) * s.powi(5)
    }

    fn wgsl(&self) -> Option<Cow<'static, str>> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{BuiltinKernel, CubicSpline, FixedKernel, Poly6};

    #[test]
    fn table_reproduces_the_kernel() {
        let h = 0.05;
        let t = TabulatedKernel::from_kernel(&BuiltinKernel::<Poly6>::default(), h);
        let k = Poly6::new(h);
        for i in 1..100 {
            let r = i as f32 * h / 100.0;
            let d = Vec3A::new(r, 0.0, 0.0);
            assert!((SphKernel::w(&t, r, r * r) - k.w(r, r * r)).abs() <= 1e-5 * k.w(0.0, 0.0));
            assert!(
                (t.grad(d, r) - k.grad(d, r)).length() <= 1e-4 * k.grad(d, r).length().max(1.0)
            );
        }
        crate::kernels::testing::check(&t, 1e-3, false);
    }

    #[test]
    fn tabulated_cubic_integrates_to_one() {
        let t = TabulatedKernel::from_kernel(&BuiltinKernel::<CubicSpline>::default(), 1.0);
        assert!((crate::kernels::testing::integral(&t) - 1.0).abs() < 1e-3);
        assert_eq!(Kernel::name(&t), CubicSpline::NAME);
    }
}
