//! The safe traits a plugin author implements; [`crate::declare_plugin!`] turns them into
//! the C tables. Types here are plain Rust and never cross the boundary themselves.

use std::ffi::CStr;

/// An SPH smoothing kernel, in Müller's convention (h is the support radius).
///
/// `Send + Sync` because the host shares one instance between threads.
pub trait PluginKernel: Sized + Send + Sync + 'static {
    /// Stage name within the plugin (`c"c2"` registers as `<plugin>.c2`).
    const NAME: &'static CStr;
    /// One-line description for `spherode stages`.
    const SUMMARY: &'static CStr;
    /// Builds the kernel from its RON params (`()` means defaults); `Err` explains why not.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Support radius in units of h.
    fn support(&self) -> f32 {
        1.0
    }
    /// W(r, h) for a distance r ≥ 0.
    fn w(&self, r: f32, h: f32) -> f32;
    /// ∇W at the offset r = x_i − x_j.
    fn grad_w(&self, r: [f32; 3], h: f32) -> [f32; 3];
    /// ∇²W(r, h).
    fn laplacian_w(&self, r: f32, h: f32) -> f32;
    /// WGSL defining `fn kernel_w(r: f32, h: f32) -> f32`,
    /// `fn kernel_grad_w(r: vec3<f32>, h: f32) -> vec3<f32>` and
    /// `fn kernel_laplacian_w(r: f32, h: f32) -> f32`, for the GPU backend. Must be
    /// NUL-terminated (write `c"..."`) so no copy is needed at the boundary.
    fn wgsl(&self) -> Option<&'static CStr> {
        None
    }
}

/// A neighbor search producing CSR neighborhoods.
///
/// `&mut self` lets the search keep its grid between calls.
pub trait PluginNeighborSearch: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the search from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Fills `offsets` (`positions.len() + 1` entries) and `indices` with each point's
    /// neighbors within `radius`, itself included, ascending. Both vectors arrive cleared.
    fn find(
        &mut self,
        positions: &[[f32; 3]],
        radius: f32,
        offsets: &mut Vec<u32>,
        indices: &mut Vec<u32>,
    ) -> Result<(), String>;
}

/// A mesh lent to a sampler: slices into the host's arrays.
#[derive(Debug, Clone, Copy)]
pub struct MeshRef<'a> {
    /// Vertex positions.
    pub positions: &'a [[f32; 3]],
    /// Triangles as indices into `positions` (the host checked they are in range).
    pub triangles: &'a [[u32; 3]],
    /// Per-vertex normals, when the mesh has them.
    pub normals: Option<&'a [[f32; 3]]>,
}

/// What the host asks a sampler for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleSpec {
    /// Number of points for surface samplers.
    pub count: usize,
    /// Lattice spacing for volume samplers.
    pub spacing: Option<f32>,
    /// Same seed, same points.
    pub seed: u64,
    /// Interpolate vertex normals instead of using face normals.
    pub vertex_normals: bool,
}

/// A sampler's answer.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SampleResult {
    /// Point positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Triangles that received at least one point.
    pub triangles_used: usize,
    /// Smallest distance between two points, when measured.
    pub min_distance: Option<f32>,
}

/// A mesh sampler. Must be deterministic for a seed: the host may call twice when its
/// buffers turn out too small.
pub trait PluginSampler: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the sampler from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Samples `mesh` as `spec` asks.
    fn sample(&self, mesh: &MeshRef<'_>, spec: &SampleSpec) -> Result<SampleResult, String>;
}

/// True when `params_ron` means "all defaults": empty, `()` or `{}` (whitespace allowed).
/// Lets a plugin without parameters refuse anything else without a RON parser.
pub fn params_are_default(params_ron: &str) -> bool {
    let t: String = params_ron.chars().filter(|c| !c.is_whitespace()).collect();
    matches!(t.as_str(), "" | "()" | "{}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_params_are_recognised() {
        assert!(params_are_default(" ( ) "));
        assert!(params_are_default("{}"));
        assert!(params_are_default(""));
        assert!(!params_are_default("(a: 1)"));
    }
}
