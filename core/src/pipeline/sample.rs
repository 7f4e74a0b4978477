use super::StageSpec;
use crate::stages::NormalSource;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Sampling a mesh into a point cloud as a pipeline of its own (no fluid): `spherode run`
/// writes `cloud.ply` and renders it; `spherode compare --vary sample.sampler.kind=...`
/// compares samplers on it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SampleSettings {
    /// The mesh file (OBJ, STL or PLY); relative to the pipeline file's folder when loaded
    /// from one.
    pub mesh: PathBuf,
    /// The sampler (kind `sampler`).
    pub sampler: StageSpec,
    /// Points for surface samplers.
    pub count: usize,
    /// Lattice spacing for the `volume` sampler (mesh units).
    pub spacing: Option<f32>,
    /// Normal source for surface samplers.
    pub normals: NormalSource,
}

impl Default for SampleSettings {
    fn default() -> Self {
        SampleSettings {
            mesh: PathBuf::new(),
            sampler: StageSpec::named("alias"),
            count: 100_000,
            spacing: None,
            normals: NormalSource::Face,
        }
    }
}
