//! `spherode.render`: points to an RGBA image with the CLI's renderers, falling back to
//! `cpu_splat` without a GPU adapter exactly as `spherode render` does.

use crate::errors;
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray3, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use spherode_core::pipeline::{CameraSpec, RenderSettings, StageSpec};
use spherode_core::{Camera, Image, PointCloud, Renderer, SplatCloud};
use std::collections::HashMap;
use std::ffi::CString;
use std::sync::{LazyLock, Mutex};

/// A renderer and the fallback warning it came with.
type Cached = (Box<dyn Renderer>, Option<String>);

/// Renderers made so far, by name, with the fallback warning they came with: a wgpu
/// renderer opens a device, which is too slow to do for every image.
static RENDERERS: LazyLock<Mutex<HashMap<String, Cached>>> =
    LazyLock::new(|| Mutex::new(HashMap::new()));

/// Renders `splats` with the renderer `name` (cached), warning once per call if it fell back.
pub(crate) fn render_splats<'py>(
    py: Python<'py>,
    name: &str,
    splats: &SplatCloud,
    camera: &Camera,
    settings: &RenderSettings,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let spec = StageSpec {
        kind: name.to_string(),
        params: ron::Value::Unit,
    };
    let (image, warning, used): (Image, Option<String>, String) = py
        .allow_threads(|| {
            let mut cache = RENDERERS.lock().unwrap_or_else(|e| e.into_inner());
            if !cache.contains_key(name) {
                let made = spherode_render::renderer_with_fallback(&crate::registry(), &spec)?;
                cache.insert(name.to_string(), made);
            }
            let (renderer, warning) = cache.get_mut(name).expect("inserted above");
            let image = renderer.render(splats, camera, &settings.lighting)?;
            Ok::<_, spherode_core::Error>((image, warning.clone(), renderer.name().to_string()))
        })
        .map_err(errors::core)?;
    if let Some(w) = warning {
        let msg = CString::new(w.trim_start_matches("warning: ")).unwrap_or_default();
        PyErr::warn(py, &py.get_type::<PyRuntimeWarning>(), &msg, 1)?;
    }
    let _ = used;
    image_array(py, image)
}

/// An RGBA image as an (H, W, 4) uint8 array.
pub(crate) fn image_array(py: Python<'_>, image: Image) -> PyResult<Bound<'_, PyArray3<u8>>> {
    let shape = (image.height as usize, image.width as usize, 4);
    Array3::from_shape_vec(shape, image.rgba)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyValueError::new_err(format!("image of the wrong size: {e}")))
}

/// A camera spec from `(eye, target, up, fov)`.
type CameraArgs = ([f32; 3], [f32; 3], [f32; 3], f32);

/// Renders points (N, 3) float32 with optional normals (N, 3) and colours (N, 3) uint8.
#[pyfunction]
#[pyo3(signature = (points, normals, colors, width, height, camera, renderer, radius))]
#[allow(clippy::too_many_arguments)]
pub fn render_points<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f32>,
    normals: Option<PyReadonlyArray2<'py, f32>>,
    colors: Option<PyReadonlyArray2<'py, u8>>,
    width: u32,
    height: u32,
    camera: Option<CameraArgs>,
    renderer: &str,
    radius: Option<f32>,
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let vec3s = |a: &numpy::ndarray::ArrayView2<'_, f32>| -> Vec<glam::Vec3> {
        a.rows()
            .into_iter()
            .map(|r| glam::Vec3::new(r[0], r[1], r[2]))
            .collect()
    };
    let p = points.as_array();
    let n = p.nrows();
    if p.ncols() != 3 || n == 0 {
        return Err(PyValueError::new_err(format!(
            "points must be (N, 3) with N > 0; got {:?}",
            p.shape()
        )));
    }
    if width == 0 || height == 0 {
        return Err(PyValueError::new_err("width and height must be positive"));
    }
    let mut cloud = PointCloud {
        positions: vec3s(&p),
        normals: Vec::new(),
        colors: None,
    };
    if let Some(nm) = &normals {
        let nm = nm.as_array();
        if nm.shape() != p.shape() {
            return Err(PyValueError::new_err(
                "normals must have the shape of points",
            ));
        }
        cloud.normals = vec3s(&nm);
    }
    if let Some(c) = &colors {
        let c = c.as_array();
        if c.shape() != p.shape() {
            return Err(PyValueError::new_err(
                "colors must have the shape of points",
            ));
        }
        cloud.colors = Some(c.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect());
    }
    let settings = RenderSettings {
        renderer: StageSpec::named(renderer),
        width,
        height,
        camera: camera.map(|(eye, target, up, fov)| CameraSpec {
            eye: eye.into(),
            target: target.into(),
            up: up.into(),
            fov,
        }),
        ..Default::default()
    };
    let (splats, cam) = py.allow_threads(|| {
        let splats = spherode_render::splats_from_cloud(&cloud, radius);
        let cam = spherode_render::camera_for(&settings, &cloud.bounds());
        (splats, cam)
    });
    render_splats(py, renderer, &splats, &cam, &settings)
}
