//! A plugin renderer seen as a core [`Renderer`].

use super::call::{call, plugin_error, Handle};
use crate::camera::Camera;
use crate::error::Result;
use crate::frame::SplatCloud;
use crate::image::Image;
use crate::stages::{Lighting, Renderer};
use glam::Vec3;
use spherode_plugin_abi::{CameraC, LightingC, RendererVTable, SplatsView};
use std::path::Path;

/// A CPU renderer living in a plugin: the splat arrays are lent as they are (`Vec3` is three
/// packed `f32`s), the image comes back in a buffer the host owns, one call per frame. The
/// host refuses an image of another size than the camera's.
pub struct ForeignRenderer {
    handle: Handle,
    vt: &'static RendererVTable,
}

/// `glam::Vec3` slices are `[f32; 3]` slices.
fn packed(v: &[Vec3]) -> *const [f32; 3] {
    const _: () = assert!(size_of::<Vec3>() == 12 && align_of::<Vec3>() == 4);
    v.as_ptr().cast()
}

impl ForeignRenderer {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &Path,
        name: &str,
        vt: &'static RendererVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignRenderer { handle, vt })
    }
}

impl Renderer for ForeignRenderer {
    fn name(&self) -> &str {
        &self.handle.name
    }

    fn render(
        &mut self,
        splats: &SplatCloud,
        camera: &Camera,
        lighting: &Lighting,
    ) -> Result<Image> {
        splats.validate()?;
        let (path, name) = (&self.handle.path, &self.handle.name);
        let view = SplatsView {
            n: splats.len(),
            position: packed(&splats.positions),
            normal: packed(&splats.normals),
            color: splats.colors.as_ptr(),
            radius: splats.radii.as_ptr(),
        };
        let cam = CameraC {
            eye: camera.eye.to_array(),
            target: camera.target.to_array(),
            up: camera.up.to_array(),
            fov_y_deg: camera.fov_y_deg,
            width: camera.width,
            height: camera.height,
            near: camera.near,
            far: camera.far,
            view_projection: camera.view_projection().to_cols_array(),
        };
        let light = LightingC {
            background: lighting.background,
            key_direction: lighting.key_direction.to_array(),
            key_intensity: lighting.key_intensity,
            headlight_intensity: lighting.headlight_intensity,
            ambient: lighting.ambient,
            specular: lighting.specular,
            shininess: lighting.shininess,
        };
        let capacity = camera.width as usize * camera.height as usize * 4;
        let mut rgba = vec![0u8; capacity];
        let mut written = 0usize;
        let f = self.vt.render;
        // SAFETY: live handle used through &mut self; the splat arrays hold n elements each
        // (validated above), `rgba` holds `capacity` bytes.
        call(path, name, "render", |e, l| unsafe {
            f(
                self.handle.ptr,
                &view,
                &cam,
                &light,
                rgba.as_mut_ptr(),
                capacity,
                &mut written,
                e,
                l,
            )
        })?;
        if written != capacity {
            return Err(plugin_error(
                path,
                format!(
                    "{name} (renderer): render returned {written} bytes for a {}×{} RGBA image ({capacity} bytes)",
                    camera.width, camera.height
                ),
            ));
        }
        Ok(Image {
            width: camera.width,
            height: camera.height,
            rgba,
        })
    }
}
