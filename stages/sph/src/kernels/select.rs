//! The kernel chosen for a role, as a closed enum: static dispatch (a predictable match, no
//! virtual call) for the roles the solver does not monomorphize over.

use super::{
    BuiltinKernel, CubicSpline, FixedKernel, Poly6, SphKernel, Spiky, TabulatedKernel,
    ViscosityKernel,
};
use glam::Vec4;

/// One of the built-in kernels at a fixed h, or a tabulated plugin kernel.
#[derive(Debug, Clone)]
pub enum KernelImpl {
    /// Müller poly6.
    Poly6(Poly6),
    /// Müller spiky.
    Spiky(Spiky),
    /// Müller viscosity.
    Viscosity(ViscosityKernel),
    /// Monaghan cubic spline.
    CubicSpline(CubicSpline),
    /// Any other kernel, sampled once.
    Tabulated(TabulatedKernel),
}

impl KernelImpl {
    /// `kernel` at support radius `h`: a built-in (recognized by its type, not its name) as
    /// its fixed-h struct, so the solver monomorphizes over it; any other kernel (a plugin's)
    /// sampled once into a table.
    pub fn from_kernel(kernel: &dyn spherode_core::Kernel, h: f32) -> KernelImpl {
        if let Some(any) = spherode_core::Kernel::as_any(kernel) {
            if any.is::<BuiltinKernel<Poly6>>() {
                return KernelImpl::Poly6(Poly6::new(h));
            }
            if any.is::<BuiltinKernel<Spiky>>() {
                return KernelImpl::Spiky(Spiky::new(h));
            }
            if any.is::<BuiltinKernel<ViscosityKernel>>() {
                return KernelImpl::Viscosity(ViscosityKernel::new(h));
            }
            if any.is::<BuiltinKernel<CubicSpline>>() {
                return KernelImpl::CubicSpline(CubicSpline::new(h));
            }
        }
        KernelImpl::Tabulated(TabulatedKernel::from_kernel(kernel, h))
    }
}

/// Calls a generic function with the concrete kernel inside a [`KernelImpl`], so the callee
/// is monomorphized per kernel type: `with_kernel!(k, |kk| density_pass(kk, ...))`.
#[macro_export]
#[doc(hidden)]
macro_rules! with_kernel {
    ($k:expr, |$v:ident| $body:expr) => {
        match $k {
            $crate::kernels::KernelImpl::Poly6($v) => $body,
            $crate::kernels::KernelImpl::Spiky($v) => $body,
            $crate::kernels::KernelImpl::Viscosity($v) => $body,
            $crate::kernels::KernelImpl::CubicSpline($v) => $body,
            $crate::kernels::KernelImpl::Tabulated($v) => $body,
        }
    };
}

impl SphKernel for KernelImpl {
    #[inline]
    fn radius(&self) -> f32 {
        with_kernel!(self, |k| k.radius())
    }

    #[inline]
    fn w(&self, r: f32, r2: f32) -> f32 {
        with_kernel!(self, |k| k.w(r, r2))
    }

    #[inline]
    fn grad_over_r(&self, r: f32) -> f32 {
        with_kernel!(self, |k| k.grad_over_r(r))
    }

    #[inline]
    fn w4(&self, r: Vec4, r2: Vec4) -> Vec4 {
        with_kernel!(self, |k| k.w4(r, r2))
    }

    #[inline]
    fn grad_over_r4(&self, r: Vec4) -> Vec4 {
        with_kernel!(self, |k| k.grad_over_r4(r))
    }

    #[inline]
    fn lap4(&self, r: Vec4) -> Vec4 {
        with_kernel!(self, |k| k.lap4(r))
    }

    #[inline]
    fn lap(&self, r: f32) -> f32 {
        with_kernel!(self, |k| k.lap(r))
    }
}
