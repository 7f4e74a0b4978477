//! The wgpu renderers: `splat`, `hq_splat` and `sphere_impostor`.
//!
//! All three draw one instanced quad per splat from the same instance buffer layout and the
//! same uniforms (`shaders/common.wgsl`); they differ in fragment shaders and passes.

mod device;
mod globals;
mod pipelines;
mod renderer;

pub use device::DeviceLook;
pub use renderer::{GpuParams, GpuSplatRenderer, GpuStyle};
