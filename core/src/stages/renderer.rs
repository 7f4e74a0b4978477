use crate::camera::Camera;
use crate::error::Result;
use crate::frame::SplatCloud;
use crate::image::Image;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Lights and background, shared by every renderer so their images agree.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Lighting {
    /// Background colour (linear RGB, 0..1).
    pub background: [f32; 3],
    /// Direction *towards* the key light, in world space.
    pub key_direction: Vec3,
    /// Key light strength.
    pub key_intensity: f32,
    /// Strength of a light at the eye (fills what the key light misses).
    pub headlight_intensity: f32,
    /// Ambient term.
    pub ambient: f32,
    /// Specular strength.
    pub specular: f32,
    /// Phong exponent.
    pub shininess: f32,
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            background: [0.08, 0.09, 0.11],
            key_direction: Vec3::new(0.4, 0.8, 0.45),
            key_intensity: 0.75,
            headlight_intensity: 0.25,
            ambient: 0.12,
            specular: 0.25,
            shininess: 32.0,
        }
    }
}

/// Draws oriented splats into an RGBA image.
pub trait Renderer: Send {
    /// The registered name.
    fn name(&self) -> &str;
    /// Renders `splats` as seen by `camera` (whose size is the image size).
    fn render(
        &mut self,
        splats: &SplatCloud,
        camera: &Camera,
        lighting: &Lighting,
    ) -> Result<Image>;
    /// The renderer as `Any`, for a caller that can do more with a type it knows than
    /// [`render`](Self::render) offers (the live viewer draws a wgpu solver's own buffers
    /// through spherode-render's GPU renderers); `None` for renderers that only `render`.
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        None
    }
}
