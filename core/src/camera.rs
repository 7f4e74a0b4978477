//! A perspective pinhole camera, shared by every renderer so their images line up.

use crate::aabb::Aabb;
use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

/// Where the camera is and what it sees; the image size lives here too, since the aspect
/// ratio is part of the projection.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Eye position.
    pub eye: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Up direction (need not be orthogonal to the view direction).
    pub up: Vec3,
    /// Vertical field of view in degrees.
    pub fov_y_deg: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Near clip distance.
    pub near: f32,
    /// Far clip distance.
    pub far: f32,
}

impl Camera {
    /// A camera that frames `bounds` from a three-quarter view above and in front (+z), with
    /// near and far planes fitted to it.
    pub fn fit(bounds: &Aabb, width: u32, height: u32, fov_y_deg: f32) -> Camera {
        let center = bounds.center();
        let radius = (0.5 * bounds.size().length()).max(1e-3);
        let dir = Vec3::new(0.55, 0.45, 1.0).normalize();
        let half = (fov_y_deg.to_radians() * 0.5).tan();
        let aspect = width as f32 / height.max(1) as f32;
        let dist = radius / (half * aspect.min(1.0)).atan().sin().max(1e-3);
        Camera {
            eye: center + dir * dist,
            target: center,
            up: Vec3::Y,
            fov_y_deg,
            width,
            height,
            near: (dist - radius * 1.5).max(dist * 0.01),
            far: dist + radius * 1.5,
        }
    }

    /// World → view matrix (right-handed, looking down −z).
    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// View → clip matrix with depth in 0..1 (wgpu's convention).
    pub fn projection(&self) -> Mat4 {
        Mat4::perspective_rh(
            self.fov_y_deg.to_radians(),
            self.width as f32 / self.height.max(1) as f32,
            self.near,
            self.far,
        )
    }

    /// World → clip.
    pub fn view_projection(&self) -> Mat4 {
        self.projection() * self.view()
    }
}
