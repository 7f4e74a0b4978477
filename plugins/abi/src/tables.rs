//! The `repr(C)` tables that cross the library boundary.
//!
//! Rust's own ABI is not stable between compiler versions, so nothing but these tables, raw
//! pointers, fixed-size integers and floats crosses it. Every table starts with its own size so
//! the host can refuse a plugin built against a different layout before reading further.

use crate::tables_output::{ExporterVTable, RendererVTable, SurfaceVTable};
use crate::tables_step::{EosVTable, ErosionVTable, IntegratorVTable, PressureSolverVTable};
use std::ffi::{c_char, c_void};

/// The ABI version this crate speaks. Bumped on every change to a table's layout or meaning;
/// the host refuses a plugin that reports another one.
///
/// 1: kernels, neighbor searches, samplers. 2: adds integrators, equations of state,
/// pressure solvers, erosion models, exporters, renderers and surface reconstructors.
pub const ABI_VERSION: u32 = 2;

/// The symbol every plugin exports: `extern "C" fn spherode_plugin_entry() -> *const PluginInfo`.
pub const ENTRY_SYMBOL: &str = "spherode_plugin_entry";

/// The call succeeded.
pub const STATUS_OK: i32 = 0;
/// The plugin refused (bad params, bad input); the message is in the error buffer.
pub const STATUS_ERROR: i32 = 1;
/// The plugin panicked; the panic message is in the error buffer. The plugin caught the panic,
/// so the host may go on (the failing handle should not be trusted further).
pub const STATUS_PANIC: i32 = 2;
/// A caller-owned output buffer is too small; the `needed` out-parameter says how large it
/// must be. Call again with a larger buffer.
pub const STATUS_BUFFER_TOO_SMALL: i32 = 3;

/// The type of [`ENTRY_SYMBOL`].
pub type EntryFn = unsafe extern "C" fn() -> *const PluginInfo;

/// The first two fields of [`PluginInfo`], which never move: the host reads only these before
/// it has checked them, so a plugin with another layout is refused without reading past its end.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PluginHeader {
    /// The plugin's [`ABI_VERSION`].
    pub abi_version: u32,
    /// `size_of::<PluginInfo>()` as the plugin was compiled.
    pub struct_size: u32,
}

/// What a plugin's entry point returns: its name and its stages, in static memory that lives
/// as long as the library (which the host never unloads).
#[repr(C)]
#[derive(Debug)]
pub struct PluginInfo {
    /// Must equal the host's [`ABI_VERSION`].
    pub abi_version: u32,
    /// Must equal the host's `size_of::<PluginInfo>()`.
    pub struct_size: u32,
    /// The plugin's name (NUL-terminated UTF-8); stages register as `<name>.<stage>`.
    pub name: *const c_char,
    /// `n_kernels` kernel tables.
    pub kernels: *const KernelVTable,
    /// Length of `kernels`.
    pub n_kernels: usize,
    /// `n_neighbor_searches` neighbor-search tables.
    pub neighbor_searches: *const NeighborSearchVTable,
    /// Length of `neighbor_searches`.
    pub n_neighbor_searches: usize,
    /// `n_samplers` sampler tables.
    pub samplers: *const SamplerVTable,
    /// Length of `samplers`.
    pub n_samplers: usize,
    /// `n_integrators` integrator tables (ABI 2).
    pub integrators: *const IntegratorVTable,
    /// Length of `integrators`.
    pub n_integrators: usize,
    /// `n_equations_of_state` equation-of-state tables (ABI 2).
    pub equations_of_state: *const EosVTable,
    /// Length of `equations_of_state`.
    pub n_equations_of_state: usize,
    /// `n_pressure_solvers` pressure-solver tables (ABI 2).
    pub pressure_solvers: *const PressureSolverVTable,
    /// Length of `pressure_solvers`.
    pub n_pressure_solvers: usize,
    /// `n_erosion_models` erosion-model tables (ABI 2).
    pub erosion_models: *const ErosionVTable,
    /// Length of `erosion_models`.
    pub n_erosion_models: usize,
    /// `n_exporters` exporter tables (ABI 2).
    pub exporters: *const ExporterVTable,
    /// Length of `exporters`.
    pub n_exporters: usize,
    /// `n_renderers` renderer tables (ABI 2).
    pub renderers: *const RendererVTable,
    /// Length of `renderers`.
    pub n_renderers: usize,
    /// `n_surfaces` surface-reconstructor tables (ABI 2).
    pub surfaces: *const SurfaceVTable,
    /// Length of `surfaces`.
    pub n_surfaces: usize,
}

// SAFETY: every pointer in a PluginInfo points to immutable static data (C strings, vtable
// arrays), so sharing the table between threads cannot race.
unsafe impl Sync for PluginInfo {}
unsafe impl Send for PluginInfo {}

/// Builds a stage instance: parses `params_ron` (NUL-terminated RON text, `()` for defaults),
/// writes the new handle to `out` and returns [`STATUS_OK`]; on failure writes a message of at
/// most `err_len` bytes (NUL included) to `err_buf` and returns another status.
pub type CreateFn = unsafe extern "C" fn(
    params_ron: *const c_char,
    err_buf: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32;

/// Frees a handle made by the matching `create`. Never called twice on one handle.
pub type DestroyFn = unsafe extern "C" fn(handle: *mut c_void);

/// Evaluates a scalar kernel function for `n` distances `r[i]` into `out[i]`.
pub type ScalarBatchFn = unsafe extern "C" fn(
    handle: *const c_void,
    r: *const f32,
    n: usize,
    h: f32,
    out: *mut f32,
    err_buf: *mut c_char,
    err_len: usize,
) -> i32;

/// Evaluates the kernel gradient for `n` offsets `r[i] = x_i − x_j` into `out[i]`.
pub type GradBatchFn = unsafe extern "C" fn(
    handle: *const c_void,
    r: *const [f32; 3],
    n: usize,
    h: f32,
    out: *mut [f32; 3],
    err_buf: *mut c_char,
    err_len: usize,
) -> i32;

/// An SPH smoothing kernel.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct KernelVTable {
    /// `size_of::<KernelVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated), e.g. `c2`.
    pub name: *const c_char,
    /// One-line description (NUL-terminated), shown by `spherode stages`.
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Support radius in units of h (1 in Müller's convention); NaN if the plugin panicked.
    pub support: unsafe extern "C" fn(handle: *const c_void) -> f32,
    /// W(r, h) for each distance.
    pub w_batch: ScalarBatchFn,
    /// ∇W(r, h) for each offset vector.
    pub grad_batch: GradBatchFn,
    /// ∇²W(r, h) for each distance.
    pub laplacian_batch: ScalarBatchFn,
    /// WGSL defining `kernel_w`, `kernel_grad_w`, `kernel_laplacian_w`, or null when the
    /// kernel has none. The text lives as long as the handle.
    pub wgsl: unsafe extern "C" fn(handle: *const c_void) -> *const c_char,
}

/// A neighbor search.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct NeighborSearchVTable {
    /// `size_of::<NeighborSearchVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Finds each point's neighbors within `radius` (itself included, ascending) as CSR:
    /// `offsets_out` has room for `n + 1` entries; `indices_out` for `indices_capacity`.
    /// Always writes the total pair count to `needed`; when it exceeds the capacity, returns
    /// [`STATUS_BUFFER_TOO_SMALL`] and the caller retries with a larger `indices_out`.
    pub find: unsafe extern "C" fn(
        handle: *mut c_void,
        positions: *const [f32; 3],
        n: usize,
        radius: f32,
        offsets_out: *mut u32,
        indices_out: *mut u32,
        indices_capacity: usize,
        needed: *mut usize,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

/// A triangle mesh lent to a sampler for one call.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct MeshView {
    /// Vertex positions.
    pub positions: *const [f32; 3],
    /// Number of vertices.
    pub n_positions: usize,
    /// Triangles as vertex indices (all below `n_positions`, checked by the host).
    pub triangles: *const [u32; 3],
    /// Number of triangles.
    pub n_triangles: usize,
    /// Per-vertex normals (`n_positions` of them), or null when the mesh has none.
    pub normals: *const [f32; 3],
}

/// What a sampler is asked for.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SampleRequestC {
    /// Number of points for surface samplers.
    pub count: usize,
    /// Lattice spacing for volume samplers; 0 when not given.
    pub spacing: f32,
    /// Seed: the same seed must give the same points.
    pub seed: u64,
    /// 1 to interpolate vertex normals, 0 for face normals.
    pub vertex_normals: u32,
}

/// Caller-owned output arrays of a sampler call.
#[repr(C)]
#[derive(Debug)]
pub struct SampleOutputC {
    /// Room for `capacity` positions.
    pub positions: *mut [f32; 3],
    /// Room for `capacity` normals.
    pub normals: *mut [f32; 3],
    /// Length of both arrays.
    pub capacity: usize,
    /// Written by the plugin: the number of points (when it exceeds `capacity`, the status is
    /// [`STATUS_BUFFER_TOO_SMALL`] and nothing else is meaningful).
    pub written: usize,
    /// Written by the plugin: triangles that received a point.
    pub triangles_used: usize,
    /// Written by the plugin: smallest distance between two points, or NaN when not measured.
    pub min_distance: f32,
}

/// A mesh sampler.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SamplerVTable {
    /// `size_of::<SamplerVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Samples `mesh` as `request` asks into `output` (see [`SampleOutputC`]).
    pub sample: unsafe extern "C" fn(
        handle: *const c_void,
        mesh: *const MeshView,
        request: *const SampleRequestC,
        output: *mut SampleOutputC,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

// SAFETY: vtables hold only function pointers and pointers to static C strings.
unsafe impl Sync for KernelVTable {}
unsafe impl Send for KernelVTable {}
unsafe impl Sync for NeighborSearchVTable {}
unsafe impl Send for NeighborSearchVTable {}
unsafe impl Sync for SamplerVTable {}
unsafe impl Send for SamplerVTable {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_a_prefix_of_plugin_info() {
        assert_eq!(std::mem::offset_of!(PluginInfo, abi_version), 0);
        assert_eq!(std::mem::offset_of!(PluginInfo, struct_size), 4);
        assert_eq!(std::mem::size_of::<PluginHeader>(), 8);
    }
}
