use glam::Vec3A;
use std::borrow::Cow;

/// A smoothing kernel W(r, h) with compact support, h being the radius where it reaches zero
/// (Müller's convention, so every kernel here is scaled to vanish at r = h).
pub trait Kernel: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Support radius in units of h (1 for every kernel in Müller's convention).
    fn support(&self) -> f32 {
        1.0
    }
    /// W(r, h) for a distance r ≥ 0.
    fn w(&self, r: f32, h: f32) -> f32;
    /// ∇W at offset r = x_i − x_j.
    fn grad_w(&self, r: Vec3A, h: f32) -> Vec3A;
    /// ∇²W(r, h).
    fn laplacian_w(&self, r: f32, h: f32) -> f32;
    /// WGSL source defining `fn kernel_w(r: f32, h: f32) -> f32`,
    /// `fn kernel_grad_w(r: vec3<f32>, h: f32) -> vec3<f32>` and
    /// `fn kernel_laplacian_w(r: f32, h: f32) -> f32`, for the GPU backend.
    fn wgsl(&self) -> Option<Cow<'static, str>> {
        None
    }
    /// The concrete value behind the trait object, so a solver can recognize its own
    /// built-in kernels and monomorphize over them instead of tabulating; `None` (the
    /// default, and every plugin) means "use the trait methods".
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
}
