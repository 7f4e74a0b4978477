//! The camera a run renders with: fixed from the pipeline, or fitted to the bounds.

use glam::Vec3;
use spherode_core::pipeline::RenderSettings;
use spherode_core::{Aabb, Camera};

/// The camera for `settings` at its image size. A fixed `camera` keeps its eye, target, up
/// and fov, with near and far planes fitted around `bounds` (so depth precision is spent on
/// the scene); otherwise [`Camera::fit`] frames `bounds` with `settings.fov`.
pub fn camera_for(settings: &RenderSettings, bounds: &Aabb) -> Camera {
    let (w, h) = (settings.width, settings.height);
    let bounds = if bounds.is_empty() {
        Aabb::new(Vec3::splat(-0.5), Vec3::splat(0.5))
    } else {
        *bounds
    };
    match &settings.camera {
        None => Camera::fit(&bounds, w, h, settings.fov),
        Some(spec) => {
            let (near, far) = clip_planes(spec.eye, &bounds);
            Camera {
                eye: spec.eye,
                target: spec.target,
                up: spec.up,
                fov_y_deg: spec.fov,
                width: w,
                height: h,
                near,
                far,
            }
        }
    }
}

/// Near and far distances that enclose `bounds` as seen from `eye`.
pub(crate) fn clip_planes(eye: Vec3, bounds: &Aabb) -> (f32, f32) {
    let radius = (0.5 * bounds.size().length()).max(1e-3);
    let d = (bounds.center() - eye).length();
    let far = d + radius * 1.5;
    let near = (d - radius * 1.5).max(far * 1e-4).max(1e-4);
    (near, far)
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::pipeline::CameraSpec;

    #[test]
    fn fixed_camera_keeps_its_pose_and_encloses_the_scene() {
        let bounds = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let spec = CameraSpec {
            eye: Vec3::new(0.5, 0.5, 5.0),
            target: Vec3::splat(0.5),
            up: Vec3::Y,
            fov: 30.0,
        };
        let s = RenderSettings {
            camera: Some(spec),
            width: 64,
            height: 32,
            ..Default::default()
        };
        let c = camera_for(&s, &bounds);
        assert_eq!(
            (c.eye, c.fov_y_deg, c.width, c.height),
            (spec.eye, 30.0, 64, 32)
        );
        assert!(c.near > 0.0 && c.near < 4.0 && c.far > 5.5);
        let fitted = camera_for(&RenderSettings::default(), &bounds);
        assert!((fitted.target - Vec3::splat(0.5)).length() < 1e-6);
    }
}
