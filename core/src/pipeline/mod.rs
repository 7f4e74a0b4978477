//! The pipeline schema: everything a run needs, in one RON file.
//!
//! Each section lives in its own file. Every struct denies unknown keys (so a typo is an
//! error, not a silently ignored setting) and defaults every key (so a pipeline names only
//! what it changes). `docs/PIPELINE.md` documents each key.

mod erosion;
mod load;
pub mod materials;
mod overrides;
mod paths;
mod render;
mod run;
mod sample;
mod scene;
mod sph;
mod validate;

pub use erosion::{ErosionSettings, Material};
pub use load::{load_pipeline, parse_pipeline};
pub use overrides::apply_overrides;
pub use paths::{check_files, pipeline_dir, pipeline_files, resolve_paths};
pub use render::{CameraSpec, ColorBy, PhaseColors, RenderSettings};
pub use run::{ExportSettings, RunSettings, SurfaceExport, SurfaceFormat};
pub use sample::SampleSettings;
pub use scene::{FluidBlock, Scene, SolidSpec};
pub use sph::{
    Backend, BoundaryKind, BoundarySettings, KernelChoice, KernelRoles, PressureForm, SphSettings,
    SurfaceTension, TimeStep,
};
pub use validate::{validate_physics, validate_stages};

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A whole pipeline file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Pipeline {
    /// Name of the run; the default output folder is `out/<name>/`.
    pub name: String,
    /// Seed for every random choice (sampling, jitter); same seed, same run.
    pub seed: u64,
    /// Plugin libraries to load before stages are resolved.
    pub plugins: Vec<PathBuf>,
    /// A mesh to sample into a point cloud, for sampling pipelines.
    pub sample: Option<SampleSettings>,
    /// What is simulated: the domain, fluid blocks and solids.
    pub scene: Scene,
    /// SPH settings.
    pub sph: SphSettings,
    /// Erosion model, if the solids erode.
    pub erosion: Option<ErosionSettings>,
    /// Duration and frame rate.
    pub run: RunSettings,
    /// Rendering of frames to PNG, if wanted.
    pub render: Option<RenderSettings>,
    /// Particle snapshots and metrics.
    pub export: ExportSettings,
}

impl Default for Pipeline {
    fn default() -> Self {
        Pipeline {
            name: "untitled".into(),
            seed: 1,
            plugins: Vec::new(),
            sample: None,
            scene: Scene::default(),
            sph: SphSettings::default(),
            erosion: None,
            run: RunSettings::default(),
            render: None,
            export: ExportSettings::default(),
        }
    }
}

impl Pipeline {
    /// The pipeline as pretty RON, as written to `pipeline.ron` beside a run's outputs.
    pub fn to_ron(&self) -> String {
        let cfg = ron::ser::PrettyConfig::new()
            .depth_limit(6)
            .struct_names(false);
        ron::ser::to_string_pretty(self, cfg).expect("pipelines always serialize")
    }
}

/// A stage chosen by name, with its own parameters: `(kind: "sorted_grid", params: (...))`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageSpec {
    /// The registered name.
    pub kind: String,
    /// The stage's own settings; `()` for its defaults.
    #[serde(default = "unit")]
    pub params: ron::Value,
}

fn unit() -> ron::Value {
    ron::Value::Unit
}

impl StageSpec {
    /// A stage with default params.
    pub fn named(kind: &str) -> Self {
        StageSpec {
            kind: kind.to_string(),
            params: ron::Value::Unit,
        }
    }
}
