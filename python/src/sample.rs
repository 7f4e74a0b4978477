//! `spherode.sample`: a mesh (a file, or vertex and face arrays) to points, through the same
//! samplers and registry as `spherode sample`.

use crate::errors;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use spherode_core::registry::SamplerKind;
use spherode_core::{Mesh, NormalSource, SampleRequest};
use spherode_sampling::{PickMethod, SurfaceSampler};
use std::path::{Path, PathBuf};

/// Points, normals and (for the surface samplers) the triangle of every point.
type Arrays<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray2<f32>>,
    Option<Bound<'py, PyArray1<u32>>>,
);

/// Rows of three as an (N, 3) array.
pub(crate) fn vec3_array<'py>(py: Python<'py>, rows: &[[f32; 3]]) -> Bound<'py, PyArray2<f32>> {
    let flat: Vec<f32> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), 3), flat)
        .expect("rows of three")
        .into_pyarray(py)
}

#[allow(clippy::too_many_arguments)]
fn sample_mesh<'py>(
    py: Python<'py>,
    mesh: Mesh,
    n: usize,
    sampler: &str,
    params: &str,
    seed: u64,
    normals: &str,
    spacing: Option<f32>,
) -> PyResult<Arrays<'py>> {
    let normals: NormalSource = normals
        .parse()
        .map_err(|e: String| PyValueError::new_err(format!("normals: {e}")))?;
    let params: ron::Value = ron::from_str(params)
        .map_err(|e| PyValueError::new_err(format!("params is not RON ({e}): {params}")))?;
    let request = SampleRequest {
        count: n,
        spacing,
        seed,
        normals,
    };
    // The surface samplers are the registry's own (no params), called so that they also say
    // which triangle each point is on; any other sampler goes through the registry as the CLI
    // does.
    let method = match sampler {
        "alias" => Some(PickMethod::Alias),
        "cdf" => Some(PickMethod::Cdf),
        "seed_linear" => Some(PickMethod::SeedLinear),
        _ => None,
    };
    let unit =
        matches!(params, ron::Value::Unit) || matches!(&params, ron::Value::Map(m) if m.is_empty());
    let stage = crate::registry()
        .create::<SamplerKind>(sampler, &params)
        .map_err(errors::core)?;
    let (sampled, triangles) = py
        .allow_threads(|| match method.filter(|_| unit) {
            Some(method) => SurfaceSampler { method }
                .sample_with_triangles(&mesh, &request)
                .map(|(s, t)| (s, Some(t))),
            None => stage.sample(&mesh, &request).map(|s| (s, None)),
        })
        .map_err(errors::core)?;
    let c = &sampled.cloud;
    let points: Vec<[f32; 3]> = c.positions.iter().map(|p| p.to_array()).collect();
    let normals: Vec<[f32; 3]> = if c.normals.len() == c.len() {
        c.normals.iter().map(|p| p.to_array()).collect()
    } else {
        vec![[0.0; 3]; c.len()]
    };
    Ok((
        vec3_array(py, &points),
        vec3_array(py, &normals),
        triangles.map(|t| t.into_pyarray(py)),
    ))
}

/// Samples the mesh file at `path` (OBJ, STL or PLY, read by `load_mesh`).
#[pyfunction]
#[pyo3(signature = (path, n, sampler, params, seed, normals, spacing))]
#[allow(clippy::too_many_arguments)]
pub fn sample_path<'py>(
    py: Python<'py>,
    path: PathBuf,
    n: usize,
    sampler: &str,
    params: &str,
    seed: u64,
    normals: &str,
    spacing: Option<f32>,
) -> PyResult<Arrays<'py>> {
    let mesh = spherode_sampling::load_mesh(&path).map_err(errors::core)?;
    sample_mesh(py, mesh, n, sampler, params, seed, normals, spacing)
}

/// Samples the mesh given as vertices (V, 3) float32 and faces (F, 3) uint32.
#[pyfunction]
#[pyo3(signature = (vertices, faces, n, sampler, params, seed, normals, spacing))]
#[allow(clippy::too_many_arguments)]
pub fn sample_arrays<'py>(
    py: Python<'py>,
    vertices: PyReadonlyArray2<'py, f32>,
    faces: PyReadonlyArray2<'py, u32>,
    n: usize,
    sampler: &str,
    params: &str,
    seed: u64,
    normals: &str,
    spacing: Option<f32>,
) -> PyResult<Arrays<'py>> {
    let v = vertices.as_array();
    let f = faces.as_array();
    if v.ncols() != 3 || f.ncols() != 3 {
        return Err(PyValueError::new_err(format!(
            "vertices must be (V, 3) and faces (F, 3); got {:?} and {:?}",
            v.shape(),
            f.shape()
        )));
    }
    let positions: Vec<glam::Vec3> = v
        .rows()
        .into_iter()
        .map(|r| glam::Vec3::new(r[0], r[1], r[2]))
        .collect();
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "vertex {i} has a non-finite coordinate: {:?}",
            positions[i]
        )));
    }
    let triangles: Vec<[u32; 3]> = f.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect();
    if let Some(t) = triangles
        .iter()
        .position(|t| t.iter().any(|&i| i as usize >= positions.len()))
    {
        return Err(PyValueError::new_err(format!(
            "face {t} names vertex {:?}, but there are {} vertices",
            triangles[t],
            positions.len()
        )));
    }
    let mut mesh = Mesh {
        positions,
        triangles,
        source: Some(Path::new("<arrays>").to_path_buf()),
        ..Mesh::default()
    };
    spherode_sampling::drop_degenerate(&mut mesh);
    if mesh.triangles.is_empty() {
        return Err(PyValueError::new_err(
            "the mesh has no triangles of non-zero area",
        ));
    }
    sample_mesh(py, mesh, n, sampler, params, seed, normals, spacing)
}
