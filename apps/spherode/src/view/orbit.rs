//! An orbit camera: drag to turn around the target, scroll to move in and out.

use glam::Vec3;
use spherode_core::{Aabb, Camera};

/// Spherical coordinates around a target, from which a [`Camera`] is made each frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// The point looked at.
    pub target: Vec3,
    /// Distance from the target.
    pub distance: f32,
    /// Angle about the vertical axis (radians).
    pub yaw: f32,
    /// Angle above the horizontal (radians), kept short of the poles.
    pub pitch: f32,
    /// Vertical field of view (degrees).
    pub fov: f32,
}

const PITCH_LIMIT: f32 = 1.5;

impl Orbit {
    /// Frames `bounds` the way [`Camera::fit`] does, so the first view matches `render`.
    pub fn fit(bounds: &Aabb, fov: f32) -> Orbit {
        let cam = Camera::fit(bounds, 16, 9, fov);
        let d = cam.eye - cam.target;
        let distance = d.length().max(1e-3);
        Orbit {
            target: cam.target,
            distance,
            yaw: d.x.atan2(d.z),
            pitch: (d.y / distance).asin(),
            fov,
        }
    }

    /// Turns by a mouse drag of (dx, dy) pixels.
    pub fn drag(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Moves in (positive steps) or out.
    pub fn zoom(&mut self, steps: f32) {
        self.distance = (self.distance * 0.9f32.powf(steps)).max(1e-4);
    }

    /// Where the eye is.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * sy, sp, cp * cy)
    }

    /// The camera for a `width` × `height` image, near and far planes around the target.
    pub fn camera(&self, width: u32, height: u32, bounds: &Aabb) -> Camera {
        let radius = (0.5 * bounds.size().length()).max(1e-3);
        Camera {
            eye: self.eye(),
            target: self.target,
            up: Vec3::Y,
            fov_y_deg: self.fov,
            width,
            height,
            near: (self.distance - 2.0 * radius).max(self.distance * 0.01),
            far: self.distance + 2.0 * radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_reproduces_the_fitted_camera() {
        let b = Aabb::new(Vec3::ZERO, Vec3::new(1.0, 0.5, 0.3));
        let o = Orbit::fit(&b, 40.0);
        let cam = Camera::fit(&b, 16, 9, 40.0);
        assert!(
            (o.eye() - cam.eye).length() < 1e-4,
            "{:?} vs {:?}",
            o.eye(),
            cam.eye
        );
    }

    #[test]
    fn drag_keeps_distance_and_clamps_pitch() {
        let mut o = Orbit::fit(&Aabb::new(Vec3::ZERO, Vec3::ONE), 40.0);
        let d = (o.eye() - o.target).length();
        o.drag(120.0, 5000.0);
        assert!(((o.eye() - o.target).length() - d).abs() < 1e-4);
        assert!(o.pitch <= PITCH_LIMIT);
        o.zoom(1.0);
        assert!(o.distance < d);
    }
}
