use crate::error::Result;
use crate::mesh::Mesh;
use crate::point_cloud::PointCloud;

crate::string_enum! {
    /// Where sampled points take their normals from.
    pub enum NormalSource {
        /// The flat normal of the triangle the point lies on.
        #[default]
        Face => "face",
        /// The vertex normals interpolated barycentrically (area-weighted normals over welded positions where the file has none).
        Vertex => "vertex",
    }
}

/// What a caller asks of a sampler. Surface samplers use `count`; `volume` uses `spacing`.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRequest {
    /// Number of points for surface samplers.
    pub count: usize,
    /// Lattice spacing for volume samplers (m, in mesh units).
    pub spacing: Option<f32>,
    /// Seed; the same seed gives the same points on any number of threads.
    pub seed: u64,
    /// Normal source.
    pub normals: NormalSource,
}

/// Facts about a sampling run that a user or a test wants to see.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SampleReport {
    /// Triangles that received at least one point (or that the sampler considered).
    pub triangles_used: usize,
    /// Degenerate triangles skipped by the loader or sampler.
    pub skipped: usize,
    /// Smallest distance between two output points, when the sampler measures it.
    pub min_distance: Option<f32>,
}

/// A sampler's output.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sampled {
    /// The points.
    pub cloud: PointCloud,
    /// What happened.
    pub report: SampleReport,
}

/// Turns a mesh into points: on its surface, or filling its interior.
pub trait Sampler: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Samples `mesh` as `request` asks.
    fn sample(&self, mesh: &Mesh, request: &SampleRequest) -> Result<Sampled>;
}
