//! A plugin sampler seen as a core [`Sampler`].

use super::call::{call, plugin_error, Done, Handle};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::point_cloud::PointCloud;
use crate::stages::{NormalSource, SampleReport, SampleRequest, Sampled, Sampler};
use glam::Vec3;
use spherode_plugin_abi::{MeshView, SampleOutputC, SampleRequestC, SamplerVTable};

/// A sampler living in a plugin; the mesh is lent by pointer, the points come back in
/// arrays the host owns.
pub struct ForeignSampler {
    handle: Handle,
    vt: &'static SamplerVTable,
}

impl ForeignSampler {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &std::path::Path,
        name: &str,
        vt: &'static SamplerVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignSampler { handle, vt })
    }
}

/// `glam::Vec3` is `repr(C)` with three `f32`s, so its slices are `[f32; 3]` slices.
fn packed(v: &[Vec3]) -> *const [f32; 3] {
    const _: () = assert!(size_of::<Vec3>() == 12 && align_of::<Vec3>() == 4);
    v.as_ptr().cast()
}

impl Sampler for ForeignSampler {
    fn name(&self) -> &str {
        &self.handle.name
    }

    fn sample(&self, mesh: &Mesh, request: &SampleRequest) -> Result<Sampled> {
        let nv = mesh.positions.len();
        if let Some(t) = mesh
            .triangles
            .iter()
            .position(|t| t.iter().any(|&i| i as usize >= nv))
        {
            return Err(Error::Input(format!(
                "{}: triangle {t} indexes past the {nv} vertices",
                mesh.display_name()
            )));
        }
        let normals = match &mesh.normals {
            Some(n) if n.len() == nv => packed(n),
            Some(n) => {
                return Err(Error::Input(format!(
                    "{}: {} normals for {nv} vertices",
                    mesh.display_name(),
                    n.len()
                )))
            }
            None => std::ptr::null(),
        };
        let view = MeshView {
            positions: packed(&mesh.positions),
            n_positions: nv,
            triangles: mesh.triangles.as_ptr(),
            n_triangles: mesh.triangles.len(),
            normals,
        };
        let req = SampleRequestC {
            count: request.count,
            spacing: request.spacing.unwrap_or(0.0),
            seed: request.seed,
            vertex_normals: u32::from(request.normals == NormalSource::Vertex),
        };
        let mut capacity = request.count.max(1024);
        for _attempt in 0..3 {
            let mut pos = vec![[0f32; 3]; capacity];
            let mut nrm = vec![[0f32; 3]; capacity];
            let mut out = SampleOutputC {
                positions: pos.as_mut_ptr(),
                normals: nrm.as_mut_ptr(),
                capacity,
                written: 0,
                triangles_used: 0,
                min_distance: f32::NAN,
            };
            let f = self.vt.sample;
            // SAFETY: live handle; the view points into `mesh` and the output into `pos`/`nrm`,
            // all alive for the call.
            let done = call(
                &self.handle.path,
                &self.handle.name,
                "sample",
                |e, l| unsafe { f(self.handle.ptr, &view, &req, &mut out, e, l) },
            )?;
            match done {
                Done::Ok if out.written <= capacity => {
                    pos.truncate(out.written);
                    nrm.truncate(out.written);
                    let cloud = PointCloud {
                        positions: pos.into_iter().map(Vec3::from_array).collect(),
                        normals: nrm.into_iter().map(Vec3::from_array).collect(),
                        colors: None,
                    };
                    let report = SampleReport {
                        triangles_used: out.triangles_used,
                        skipped: mesh.skipped_degenerate,
                        min_distance: out.min_distance.is_finite().then_some(out.min_distance),
                    };
                    return Ok(Sampled { cloud, report });
                }
                Done::Ok => {
                    return Err(plugin_error(
                        &self.handle.path,
                        format!(
                            "{}: sample claims {} points in room for {capacity}",
                            self.handle.name, out.written
                        ),
                    ))
                }
                Done::TooSmall => capacity = out.written.max(capacity + 1),
            }
        }
        Err(plugin_error(
            &self.handle.path,
            format!(
                "{}: sample does not settle on an output size (is it deterministic for a seed?)",
                self.handle.name
            ),
        ))
    }
}
