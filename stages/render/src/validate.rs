//! Input checks every renderer runs first, so that all of them fail the same clear way.

use spherode_core::{Camera, Error, Result, SplatCloud};

/// Refuses an empty cloud, inconsistent or non-finite splats, a zero-size image and a
/// degenerate camera, with a message naming the renderer.
pub fn check_inputs(renderer: &str, splats: &SplatCloud, camera: &Camera) -> Result<()> {
    if camera.width == 0 || camera.height == 0 {
        return Err(Error::Input(format!(
            "{renderer}: image size {}x{} has no pixels",
            camera.width, camera.height
        )));
    }
    if splats.is_empty() {
        return Err(Error::Input(format!(
            "{renderer}: nothing to draw: the splat cloud is empty"
        )));
    }
    splats
        .validate()
        .map_err(|e| Error::Input(format!("{renderer}: {e}")))?;
    if let Some(i) = splats.normals.iter().position(|n| !n.is_finite()) {
        return Err(Error::Input(format!(
            "{renderer}: splat {i} has a non-finite normal"
        )));
    }
    let finite = camera.eye.is_finite() && camera.target.is_finite() && camera.up.is_finite();
    let dir = camera.target - camera.eye;
    if !finite || dir.length_squared() == 0.0 || dir.cross(camera.up).length_squared() == 0.0 {
        return Err(Error::Input(format!(
            "{renderer}: camera needs finite eye, target and up, with up not along the view"
        )));
    }
    if !(camera.fov_y_deg > 0.0 && camera.fov_y_deg < 180.0) {
        return Err(Error::Input(format!(
            "{renderer}: field of view {} is not in (0, 180)",
            camera.fov_y_deg
        )));
    }
    if !(camera.near > 0.0 && camera.far > camera.near) {
        return Err(Error::Input(format!(
            "{renderer}: clip planes near {} far {} must satisfy 0 < near < far",
            camera.near, camera.far
        )));
    }
    Ok(())
}
