//! The tables of the stages that turn a frame into output: exporters, renderers and surface
//! reconstructors (ABI 2). Each call covers one whole frame.

use crate::tables::{CreateFn, DestroyFn};
use crate::views::ParticlesView;
use std::ffi::{c_char, c_void};

/// An output frame lent to an exporter.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FrameC {
    /// Output frame number (0-based).
    pub index: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Solver steps taken so far.
    pub steps: u64,
    /// Particle spacing (m).
    pub spacing: f32,
    /// The particles, walls included.
    pub particles: ParticlesView,
}

/// A frame exporter: writes files under a folder the host gives.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ExporterVTable {
    /// `size_of::<ExporterVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Writes `frame` under the existing folder `dir` (NUL-terminated UTF-8 path).
    pub write: unsafe extern "C" fn(
        handle: *mut c_void,
        frame: *const FrameC,
        dir: *const c_char,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

/// Oriented discs to draw, `n` of each array.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SplatsView {
    /// Number of splats.
    pub n: usize,
    /// Disc centres (m).
    pub position: *const [f32; 3],
    /// Unit disc normals.
    pub normal: *const [f32; 3],
    /// Linear RGB colours in 0..1.
    pub color: *const [f32; 3],
    /// Disc radii (m).
    pub radius: *const f32,
}

/// The camera, with its matrices worked out by the host so a plugin needs no maths crate.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraC {
    /// Eye position.
    pub eye: [f32; 3],
    /// Point looked at.
    pub target: [f32; 3],
    /// Up direction.
    pub up: [f32; 3],
    /// Vertical field of view (degrees).
    pub fov_y_deg: f32,
    /// Image width (pixels).
    pub width: u32,
    /// Image height (pixels).
    pub height: u32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
    /// World → clip matrix, column-major (OpenGL/wgpu convention, depth 0..1).
    pub view_projection: [f32; 16],
}

/// Lights and background, as spherode-core's `Lighting` holds them.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightingC {
    /// Background colour (linear RGB, 0..1).
    pub background: [f32; 3],
    /// Direction towards the key light (world space).
    pub key_direction: [f32; 3],
    /// Key light strength.
    pub key_intensity: f32,
    /// Strength of a light at the eye.
    pub headlight_intensity: f32,
    /// Ambient term.
    pub ambient: f32,
    /// Specular strength.
    pub specular: f32,
    /// Phong exponent.
    pub shininess: f32,
}

/// A CPU renderer: splats and camera in, RGBA8 image out.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct RendererVTable {
    /// `size_of::<RendererVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Renders into `rgba_out` (room for `capacity` = width · height · 4 bytes, rows top to
    /// bottom); `written` gets the bytes produced, which must equal `capacity`.
    pub render: unsafe extern "C" fn(
        handle: *mut c_void,
        splats: *const SplatsView,
        camera: *const CameraC,
        lighting: *const LightingC,
        rgba_out: *mut u8,
        capacity: usize,
        written: *mut usize,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

/// Caller-owned arrays a surface reconstructor fills.
#[repr(C)]
#[derive(Debug)]
pub struct MeshOutC {
    /// Room for `vertex_capacity` vertex positions.
    pub positions: *mut [f32; 3],
    /// Room for `vertex_capacity` unit vertex normals.
    pub normals: *mut [f32; 3],
    /// Length of `positions` and `normals`.
    pub vertex_capacity: usize,
    /// Room for `triangle_capacity` triangles (vertex indices, counter-clockwise from
    /// outside).
    pub triangles: *mut [u32; 3],
    /// Length of `triangles`.
    pub triangle_capacity: usize,
    /// Written by the plugin: vertices produced.
    pub n_vertices: usize,
    /// Written by the plugin: normals produced (must equal `n_vertices`).
    pub n_normals: usize,
    /// Written by the plugin: triangles produced.
    pub n_triangles: usize,
}

/// A surface reconstructor: particle positions in, triangle mesh out.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SurfaceVTable {
    /// `size_of::<SurfaceVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Reconstructs the surface of `n` points about `spacing` apart into `out`. When a
    /// count exceeds its capacity, returns [`crate::STATUS_BUFFER_TOO_SMALL`] with the counts
    /// set; the host calls again with the same points and larger arrays, and the plugin
    /// copies the mesh it kept instead of recomputing it.
    pub reconstruct: unsafe extern "C" fn(
        handle: *mut c_void,
        positions: *const [f32; 3],
        n: usize,
        spacing: f32,
        out: *mut MeshOutC,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

// SAFETY: vtables hold only function pointers and pointers to static C strings.
unsafe impl Sync for ExporterVTable {}
unsafe impl Send for ExporterVTable {}
unsafe impl Sync for RendererVTable {}
unsafe impl Send for RendererVTable {}
unsafe impl Sync for SurfaceVTable {}
unsafe impl Send for SurfaceVTable {}
