//! spherode-render: draws fluid and solid as oriented point splats.
//!
//! Four renderers of kind `renderer` share one camera and one shading model so that their
//! images agree: `splat`, `hq_splat` and `sphere_impostor` on wgpu, and `cpu_splat` in
//! software, which is also the automatic fallback when no GPU adapter exists. Around them sit
//! the pieces a run needs: turning particles or point clouds into splats, fitting a camera,
//! writing PNG frames and assembling a video.

mod camera;
mod cloud;
mod colormap;
mod colouring;
mod cpu_splat;
mod gpu;
mod normals;
mod output;
mod register;
pub mod scenes;
mod shading;
mod validate;
mod video;

pub use camera::camera_for;
pub use cloud::{mean_spacing, splats_from_cloud};
pub use colormap::viridis;
pub use colouring::{splats_from_frame, splats_from_frame_facing, SURFACE_THRESHOLD};
pub use cpu_splat::CpuSplat;
pub use gpu::{DeviceLook, GpuParams, GpuSplatRenderer, GpuStyle};
pub use normals::estimate_normals;
pub use output::{read_png, write_png};
pub use register::{register_builtin, renderer_with_fallback, FALLBACK_RENDERER};
pub use shading::{encode_pixel, linear_to_srgb, shade, srgb_to_linear, ViewLights};
pub use validate::check_inputs;
pub use video::{encode_video, encode_video_to};
