//! The kernel chosen for a role, as a closed enum: static dispatch (a predictable match, no
//! virtual call) for the roles the solver does not monomorphize over.

use super::{CubicSpline, FixedKernel, Poly6, SphKernel, Spiky, TabulatedKernel, ViscosityKernel};
use glam::Vec3A;
use spherode_core::registry::KernelKind;
use spherode_core::{Registry, Result};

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
    /// The kernel called `name` at support radius `h`: a built-in by name, anything else
    /// created through the registry (a plugin) and tabulated.
    pub fn resolve(name: &str, h: f32, registry: &Registry) -> Result<KernelImpl> {
        Ok(match name {
            Poly6::NAME => KernelImpl::Poly6(Poly6::new(h)),
            Spiky::NAME => KernelImpl::Spiky(Spiky::new(h)),
            ViscosityKernel::NAME => KernelImpl::Viscosity(ViscosityKernel::new(h)),
            CubicSpline::NAME => KernelImpl::CubicSpline(CubicSpline::new(h)),
            other => {
                let k = registry.create::<KernelKind>(other, &ron::Value::Unit)?;
                KernelImpl::Tabulated(TabulatedKernel::from_kernel(k.as_ref(), h))
            }
        })
    }

    /// A built-in kernel by name without a registry (set-up code); poly6 for other names.
    pub fn builtin_or_poly6(name: &str, h: f32) -> KernelImpl {
        match name {
            Spiky::NAME => KernelImpl::Spiky(Spiky::new(h)),
            ViscosityKernel::NAME => KernelImpl::Viscosity(ViscosityKernel::new(h)),
            CubicSpline::NAME => KernelImpl::CubicSpline(CubicSpline::new(h)),
            _ => KernelImpl::Poly6(Poly6::new(h)),
        }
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
    fn grad(&self, d: Vec3A, r: f32) -> Vec3A {
        with_kernel!(self, |k| k.grad(d, r))
    }

    #[inline]
    fn lap(&self, r: f32) -> f32 {
        with_kernel!(self, |k| k.lap(r))
    }
}
