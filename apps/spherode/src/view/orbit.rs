//! An orbit camera: drag to turn around the target, right-drag to pan, scroll to move in
//! and out.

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
        Orbit::fit_view(bounds, fov, 16, 9)
    }

    /// Frames `bounds` in a view of `width` × `height` (a narrow split view stands back
    /// further than a wide one).
    pub fn fit_view(bounds: &Aabb, fov: f32, width: u32, height: u32) -> Orbit {
        let cam = Camera::fit(bounds, width.max(1), height.max(1), fov);
        Orbit::looking(cam.eye, cam.target, fov)
    }

    /// The orbit whose eye is at `eye` looking at `target` (a pipeline's fixed camera).
    pub fn looking(eye: Vec3, target: Vec3, fov: f32) -> Orbit {
        let d = eye - target;
        let distance = d.length().max(1e-3);
        Orbit {
            target,
            distance,
            yaw: d.x.atan2(d.z),
            pitch: (d.y / distance)
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-PITCH_LIMIT, PITCH_LIMIT),
            fov,
        }
    }

    /// Turns by a mouse drag of (dx, dy) pixels.
    pub fn drag(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * 0.008;
        self.pitch = (self.pitch + dy * 0.008).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Slides the target (and eye) across the view by a drag of (dx, dy) pixels in a view
    /// `height` pixels tall, so the point under the cursor stays under it.
    pub fn pan(&mut self, dx: f32, dy: f32, height: u32) {
        let forward = (self.target - self.eye()).normalize_or(Vec3::NEG_Z);
        let right = forward.cross(Vec3::Y).normalize_or(Vec3::X);
        let up = right.cross(forward);
        let per_px =
            2.0 * self.distance * (0.5 * self.fov.to_radians()).tan() / height.max(1) as f32;
        self.target += (-dx * right + dy * up) * per_px;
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
        let (t, p) = (o.target, o.pitch);
        o.pan(10.0, 0.0, 100);
        assert!((o.target - t).length() > 0.0 && o.pitch == p);
        assert!((o.target - t).y.abs() < 1e-6, "a sideways pan stays level");
    }
}
