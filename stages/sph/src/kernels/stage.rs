//! Adapts a built-in [`FixedKernel`] to the registry's object-safe [`Kernel`] trait.

use super::FixedKernel;
use glam::Vec3A;
use spherode_core::Kernel;
use std::borrow::Cow;
use std::marker::PhantomData;

/// The registry face of a built-in kernel: evaluates for any h by building the fixed-h
/// kernel on the fly (set-up paths, tests and the plugin-facing API; the solver uses the
/// fixed-h kernel directly).
#[derive(Debug, Clone, Copy)]
pub struct BuiltinKernel<K: FixedKernel>(PhantomData<K>);

impl<K: FixedKernel> Default for BuiltinKernel<K> {
    fn default() -> Self {
        BuiltinKernel(PhantomData)
    }
}

impl<K: FixedKernel> Kernel for BuiltinKernel<K> {
    fn name(&self) -> &str {
        K::NAME
    }

    fn w(&self, r: f32, h: f32) -> f32 {
        K::new(h).w(r, r * r)
    }

    fn grad_w(&self, r: Vec3A, h: f32) -> Vec3A {
        K::new(h).grad(r, r.length())
    }

    fn laplacian_w(&self, r: f32, h: f32) -> f32 {
        K::new(h).lap(r)
    }

    fn wgsl(&self) -> Option<Cow<'static, str>> {
        Some(Cow::Borrowed(K::WGSL))
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{CubicSpline, Poly6, SphKernel, Spiky, ViscosityKernel};

    fn wgsl_defines_all<K: FixedKernel>() {
        let src = BuiltinKernel::<K>::default().wgsl().unwrap();
        for f in [
            "fn kernel_w(",
            "fn kernel_grad_w(",
            "fn kernel_laplacian_w(",
        ] {
            assert!(src.contains(f), "{} lacks {f}", K::NAME);
        }
    }

    #[test]
    fn every_builtin_has_wgsl() {
        wgsl_defines_all::<Poly6>();
        wgsl_defines_all::<Spiky>();
        wgsl_defines_all::<ViscosityKernel>();
        wgsl_defines_all::<CubicSpline>();
    }

    #[test]
    fn trait_object_matches_fixed_kernel() {
        let k = BuiltinKernel::<Poly6>::default();
        let f = Poly6::new(0.1);
        assert_eq!(k.w(0.03, 0.1), f.w(0.03, 0.0009));
        assert_eq!(k.w(0.2, 0.1), 0.0);
    }
}
