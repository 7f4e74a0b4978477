//! SPH smoothing kernels (Müller et al. 2003 eqs. 20–22, Monaghan's cubic spline).
//!
//! Each kernel is a small `Copy` struct with its constants precomputed for one support
//! radius h ([`SphKernel`]), so the solver's per-pair loops are monomorphized, inlined
//! arithmetic. [`BuiltinKernel`] adapts each one to the registry's object-safe
//! [`spherode_core::Kernel`]; a kernel that only exists as a trait object (a plugin) is
//! sampled once into a [`TabulatedKernel`].

mod cubic_spline;
mod poly6;
mod select;
mod spiky;
mod stage;
mod tabulated;
mod viscosity;

pub use cubic_spline::CubicSpline;
pub use poly6::Poly6;
pub use select::KernelImpl;
pub use spiky::Spiky;
pub use stage::BuiltinKernel;
pub use tabulated::TabulatedKernel;
pub use viscosity::ViscosityKernel;

use glam::{Vec3A, Vec4};
use spherode_core::registry::KernelKind;
use spherode_core::Registry;

/// A kernel bound to one support radius, evaluated in the solver's hot loops.
///
/// Methods take both r and r² because callers already have both (the neighbor test uses
/// r²), and each kernel uses whichever is cheaper.
pub trait SphKernel: Send + Sync {
    /// Support radius (m): the kernel is zero at and beyond it.
    fn radius(&self) -> f32;
    /// W at distance `r` (`r2` = r²).
    fn w(&self, r: f32, r2: f32) -> f32;
    /// (1/r) dW/dr at distance `r`, so that ∇W = d · this at offset d; zero at and beyond
    /// the support and at r ≈ 0. What a loop that holds its offsets by component (the force
    /// loop's four pairs at a time) multiplies them by.
    fn grad_over_r(&self, r: f32) -> f32;
    /// ∇W at offset `d` = x_i − x_j with |d| = `r`; zero at r = 0.
    #[inline]
    fn grad(&self, d: Vec3A, r: f32) -> Vec3A {
        d * self.grad_over_r(r)
    }
    /// ∇²W at distance `r`.
    fn lap(&self, r: f32) -> f32;
    /// [`SphKernel::w`] at four distances (lane by lane unless a kernel has its own).
    #[inline]
    fn w4(&self, r: Vec4, r2: Vec4) -> Vec4 {
        Vec4::new(
            self.w(r.x, r2.x),
            self.w(r.y, r2.y),
            self.w(r.z, r2.z),
            self.w(r.w, r2.w),
        )
    }
    /// [`SphKernel::grad_over_r`] at four distances (lane by lane unless a kernel has its own).
    #[inline]
    fn grad_over_r4(&self, r: Vec4) -> Vec4 {
        Vec4::new(
            self.grad_over_r(r.x),
            self.grad_over_r(r.y),
            self.grad_over_r(r.z),
            self.grad_over_r(r.w),
        )
    }
    /// [`SphKernel::lap`] at four distances (lane by lane unless a kernel has its own).
    #[inline]
    fn lap4(&self, r: Vec4) -> Vec4 {
        Vec4::new(self.lap(r.x), self.lap(r.y), self.lap(r.z), self.lap(r.w))
    }
}

/// A built-in kernel: constructible for any h, with a registered name and WGSL source.
pub trait FixedKernel: SphKernel + Copy + 'static {
    /// The registered name.
    const NAME: &'static str;
    /// One line for `spherode stages`.
    const SUMMARY: &'static str;
    /// WGSL defining `kernel_w`, `kernel_grad_w` and `kernel_laplacian_w`.
    const WGSL: &'static str;
    /// The kernel for support radius `h`.
    fn new(h: f32) -> Self;
}

/// Registers `poly6`, `spiky`, `viscosity` and `cubic_spline` (kind `kernel`).
pub fn register(reg: &mut Registry) {
    fn add<K: FixedKernel>(reg: &mut Registry) {
        reg.builtin::<KernelKind>(K::NAME, K::SUMMARY, |params| {
            spherode_core::registry::parse_params::<NoParams>("kernel", K::NAME, params)?;
            Ok(Box::new(BuiltinKernel::<K>::default()))
        });
    }
    add::<Poly6>(reg);
    add::<Spiky>(reg);
    add::<ViscosityKernel>(reg);
    add::<CubicSpline>(reg);
}

/// Kernels take no parameters; this refuses any that a pipeline passes by mistake.
#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

/// Below this fraction of h a distance counts as zero (gradients vanish there by symmetry).
pub(crate) const R_EPS: f32 = 1e-6;

/// A `Vec3A` as the four lanes it is held in (the fourth unspecified), for transposing four
/// of them; no instruction where the target keeps both in one register.
#[inline(always)]
pub(crate) fn as_lanes(v: Vec3A) -> Vec4 {
    #[cfg(target_arch = "x86_64")]
    {
        Vec4::from(std::arch::x86_64::__m128::from(v))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        v.extend(0.0)
    }
}

/// Four square roots in one instruction where the target has one.
#[inline(always)]
pub(crate) fn sqrt4(v: Vec4) -> Vec4 {
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: SSE is part of every x86_64 target, so the instruction always exists.
        Vec4::from(unsafe { std::arch::x86_64::_mm_sqrt_ps(v.into()) })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        Vec4::new(v.x.sqrt(), v.y.sqrt(), v.z.sqrt(), v.w.sqrt())
    }
}

/// max(x, 0) as one compare-and-select: the kernels' pair loops take their support's edge
/// this way rather than by a branch per pair (`f32::max` also handles NaN, in three more
/// instructions).
#[inline(always)]
pub(crate) fn positive(x: f32) -> f32 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}

#[cfg(test)]
pub(crate) mod testing {
    use super::SphKernel;
    use glam::Vec3A;

    /// ∫ W dV over the ball of radius h by composite Simpson in r (4π r² W dr).
    pub fn integral<K: SphKernel>(k: &K) -> f64 {
        let f = |r: f64| {
            let rf = r as f32;
            4.0 * std::f64::consts::PI * r * r * k.w(rf, rf * rf) as f64
        };
        crate::validation::simpson(f, 0.0, k.radius() as f64, 20_000)
    }

    /// Checks a kernel: unit integral, zero beyond h, antisymmetric gradient matching dW/dr,
    /// Laplacian matching the finite-difference Laplacian of W.
    pub fn check<K: SphKernel>(k: &K, tol: f64, check_lap: bool) {
        let h = k.radius();
        let i = integral(k);
        assert!((i - 1.0).abs() < tol, "integral {i}");
        for r in [h, 1.0001 * h, 2.0 * h] {
            assert_eq!(k.w(r, r * r), 0.0);
            assert_eq!(k.grad(Vec3A::new(r, 0.0, 0.0), r), Vec3A::ZERO);
        }
        for &q in &[0.15f32, 0.3, 0.45, 0.6, 0.8, 0.95] {
            let d = Vec3A::new(0.3, -0.5, 0.8).normalize() * (q * h);
            let r = d.length();
            let g = k.grad(d, r);
            let g2 = k.grad(-d, r);
            assert!(
                (g + g2).length() <= 1e-6 * g.length().max(1e-12),
                "antisymmetry at q={q}"
            );
            // dW/dr by central differences (f64 around the f32 evaluations).
            let e = 5e-3 * h;
            let wr = |x: f32| k.w(x, x * x) as f64;
            let dwdr = (wr(r + e) - wr(r - e)) / (2.0 * e as f64);
            let radial = g.dot(d / r) as f64;
            assert!(
                (radial - dwdr).abs() <= 5e-3 * dwdr.abs().max(1e-3 * wr(0.5 * h).abs() / h as f64),
                "gradient at q={q}: {radial} vs {dwdr}"
            );
            assert!(
                g.cross(d).length() <= 1e-4 * g.length() * r,
                "gradient is radial"
            );
            if check_lap {
                let e = 1e-2 * h;
                let d2 = (wr(r + e) - 2.0 * wr(r) + wr(r - e)) / (e as f64 * e as f64);
                let d1 = (wr(r + e) - wr(r - e)) / (2.0 * e as f64);
                let lap_fd = d2 + 2.0 / r as f64 * d1;
                let lap = k.lap(r) as f64;
                assert!(
                    (lap - lap_fd).abs()
                        <= 2e-2 * lap_fd.abs().max(0.05 * k.lap(0.5 * h).abs() as f64),
                    "laplacian at q={q}: {lap} vs {lap_fd}"
                );
            }
        }
    }
}
