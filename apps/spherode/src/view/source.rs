//! What the viewer shows: one PLY point cloud, or the particle snapshots of a run.

use anyhow::Context;
use spherode_core::pipeline::{load_pipeline, RenderSettings};
use spherode_core::{Aabb, Frame, SplatCloud};
use std::path::{Path, PathBuf};

/// A sequence of frames (one for a single cloud).
pub struct Source {
    frames: Vec<PathBuf>,
    kind: Kind,
    /// Bounds that frame every frame (the domain for runs).
    pub bounds: Aabb,
    settings: RenderSettings,
}

enum Kind {
    Cloud,
    Run { spacing: f32 },
}

impl Source {
    /// Opens `path`: a `.ply` point cloud, or a run's output folder (its `particles/*.ply`,
    /// drawn with the colours and radii of its `pipeline.ron`).
    pub fn open(path: &Path) -> anyhow::Result<Source> {
        if path.is_dir() {
            let pipeline = load_pipeline(&path.join("pipeline.ron"))
                .with_context(|| format!("{} is not a spherode run folder", path.display()))?;
            let dir = path.join("particles");
            let mut frames: Vec<PathBuf> = std::fs::read_dir(&dir)
                .with_context(|| format!("{}: no particle snapshots", dir.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "ply"))
                .collect();
            frames.sort();
            if frames.is_empty() {
                anyhow::bail!("{}: no particle snapshots (frame_*.ply)", dir.display());
            }
            Ok(Source {
                frames,
                kind: Kind::Run {
                    spacing: pipeline.scene.spacing,
                },
                bounds: pipeline.scene.domain,
                settings: pipeline.render.unwrap_or_default(),
            })
        } else {
            let cloud = spherode_export::read_cloud_ply(path)?;
            if cloud.is_empty() {
                anyhow::bail!("{}: the cloud has no points", path.display());
            }
            Ok(Source {
                frames: vec![path.to_path_buf()],
                kind: Kind::Cloud,
                bounds: cloud.bounds(),
                settings: RenderSettings::default(),
            })
        }
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// The view's render settings (lighting, field of view).
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// Loads frame `k` as splats.
    pub fn splats(&self, k: usize) -> anyhow::Result<SplatCloud> {
        let path = &self.frames[k.min(self.frames.len() - 1)];
        Ok(match self.kind {
            Kind::Cloud => {
                spherode_render::splats_from_cloud(&spherode_export::read_cloud_ply(path)?, None)
            }
            Kind::Run { spacing } => {
                let particles = spherode_export::read_particles_ply(path)?;
                let frame = Frame {
                    index: k,
                    time: 0.0,
                    steps: 0,
                    particles: &particles,
                    spacing,
                };
                spherode_render::splats_from_frame(&frame, &self.settings)
            }
        })
    }

    /// The file of frame `k`, for the window title.
    pub fn name(&self, k: usize) -> String {
        self.frames[k.min(self.frames.len() - 1)]
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    }
}
