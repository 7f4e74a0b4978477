use super::StageSpec;
use crate::stages::Lighting;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Rendering of frames.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RenderSettings {
    /// The renderer (kind `renderer`); falls back to `cpu_splat` when no adapter exists.
    pub renderer: StageSpec,
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// Fixed camera; `None` fits the domain.
    pub camera: Option<CameraSpec>,
    /// Vertical field of view for the fitted camera (degrees).
    pub fov: f32,
    /// How particles are coloured.
    pub color_by: ColorBy,
    /// Field value mapped to the two ends of the colormap; `None` uses each frame's range
    /// (speed from 0).
    pub color_range: Option<[f32; 2]>,
    /// Draw only fluid particles whose colour-field normal marks them as surface.
    pub surface_only: bool,
    /// Splat radius as a multiple of the particle spacing.
    pub radius_scale: f32,
    /// Draw the wall particles too.
    pub show_boundary: bool,
    /// Colours per phase.
    pub colors: PhaseColors,
    /// Lights and background.
    pub lighting: Lighting,
    /// Also assemble the frames into a video (mp4 via ffmpeg, else GIF).
    pub video: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            renderer: StageSpec::named("splat"),
            width: 960,
            height: 540,
            camera: None,
            fov: 40.0,
            color_by: ColorBy::Phase,
            color_range: None,
            surface_only: false,
            radius_scale: 0.9,
            show_boundary: false,
            colors: PhaseColors::default(),
            lighting: Lighting::default(),
            video: true,
        }
    }
}

/// A fixed camera.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSpec {
    /// Eye position (m).
    pub eye: Vec3,
    /// Point looked at (m).
    pub target: Vec3,
    /// Up direction.
    pub up: Vec3,
    /// Vertical field of view (degrees).
    pub fov: f32,
}

impl Default for CameraSpec {
    fn default() -> Self {
        CameraSpec {
            eye: Vec3::new(0.0, 1.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov: 40.0,
        }
    }
}

crate::string_enum! {
    /// What decides a particle's colour.
    pub enum ColorBy {
        /// Fluid, solid and sediment in their own colours.
        #[default]
        Phase => "phase",
        /// Speed through a perceptual colormap.
        Speed => "speed",
        /// Pressure through a perceptual colormap.
        Pressure => "pressure",
        /// Density through a perceptual colormap.
        Density => "density",
        /// Solids by how deep the bed has worn where they are exposed (their depth below
        /// the solid's surface as sampled); other phases in their own colours.
        ErodedDepth => "eroded_depth",
    }
}

/// Colours per phase (linear RGB, 0..1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhaseColors {
    /// Fluid.
    pub fluid: [f32; 3],
    /// Solid (used where solid points carry no colours of their own).
    pub solid: [f32; 3],
    /// Sediment.
    pub sediment: [f32; 3],
    /// Walls.
    pub boundary: [f32; 3],
}

impl Default for PhaseColors {
    fn default() -> Self {
        PhaseColors {
            fluid: [0.16, 0.45, 0.85],
            solid: [0.78, 0.62, 0.42],
            sediment: [0.55, 0.36, 0.2],
            boundary: [0.5, 0.5, 0.5],
        }
    }
}
