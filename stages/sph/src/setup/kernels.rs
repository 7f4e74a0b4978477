//! The kernel of each role, created through the registry with its params: a built-in comes
//! back as its concrete type (the solver monomorphizes over it), any other kernel is
//! tabulated once here.

use crate::kernels::{KernelImpl, SphKernel};
use spherode_core::pipeline::{KernelChoice, KernelRoles};
use spherode_core::registry::KernelKind;
use spherode_core::{Registry, Result};

/// One role's kernel: its name, the kernel at this h, and its WGSL for the GPU backend.
#[derive(Debug, Clone)]
pub struct ResolvedKernel {
    /// The registered name.
    pub name: String,
    /// The kernel at the setup's h.
    pub kernel: KernelImpl,
    /// WGSL defining `kernel_w`, `kernel_grad_w`, `kernel_laplacian_w`, if the kernel has it.
    pub wgsl: Option<String>,
}

impl ResolvedKernel {
    fn resolve(choice: &KernelChoice, h: f32, registry: &Registry) -> Result<ResolvedKernel> {
        let k = registry.create::<KernelKind>(choice.kind(), &choice.params())?;
        Ok(ResolvedKernel {
            name: choice.kind().to_string(),
            kernel: KernelImpl::from_kernel(k.as_ref(), h),
            wgsl: k.wgsl().map(|s| s.into_owned()),
        })
    }
}

/// The kernels of the four roles.
#[derive(Debug, Clone)]
pub struct KernelSet {
    /// Density summation (and the boundary weights ψ).
    pub density: ResolvedKernel,
    /// Pressure gradient.
    pub pressure: ResolvedKernel,
    /// Viscosity Laplacian.
    pub viscosity: ResolvedKernel,
    /// Colour field for surface tension.
    pub surface_tension: ResolvedKernel,
}

impl KernelSet {
    /// Each role's kernel at support radius `h`.
    pub fn resolve(roles: &KernelRoles, h: f32, registry: &Registry) -> Result<KernelSet> {
        Ok(KernelSet {
            density: ResolvedKernel::resolve(&roles.density, h, registry)?,
            pressure: ResolvedKernel::resolve(&roles.pressure, h, registry)?,
            viscosity: ResolvedKernel::resolve(&roles.viscosity, h, registry)?,
            surface_tension: ResolvedKernel::resolve(&roles.surface_tension, h, registry)?,
        })
    }

    /// The largest support (m) of the four.
    pub fn radius(&self) -> f32 {
        [
            &self.density,
            &self.pressure,
            &self.viscosity,
            &self.surface_tension,
        ]
        .iter()
        .map(|k| k.kernel.radius())
        .fold(0.0, f32::max)
    }
}
