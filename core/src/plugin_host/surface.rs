//! A plugin surface reconstructor: points in, a checked mesh out.

use super::call::{call, plugin_error, Done, Handle};
use super::views::finite3;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use glam::Vec3;
use spherode_plugin_abi::{MeshOutC, SurfaceVTable};
use std::path::Path;

/// A surface reconstructor living in a plugin (spherode-surface wraps it as a `surface`
/// stage). The mesh comes back in host-owned arrays (grown and asked again when too small,
/// the plugin keeping its mesh meanwhile) and is checked before use: one finite unit normal
/// per vertex, finite positions, triangle indices in range.
pub struct ForeignSurface {
    handle: Handle,
    vt: &'static SurfaceVTable,
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    triangles: Vec<[u32; 3]>,
}

impl ForeignSurface {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &Path,
        name: &str,
        vt: &'static SurfaceVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignSurface {
            handle,
            vt,
            positions: Vec::new(),
            normals: Vec::new(),
            triangles: Vec::new(),
        })
    }

    /// The namespaced stage name.
    pub fn name(&self) -> &str {
        &self.handle.name
    }

    /// The surface of `points` (about `spacing` apart) as a mesh with vertex normals.
    pub fn reconstruct(&mut self, points: &[Vec3], spacing: f32) -> Result<Mesh> {
        const _: () = assert!(size_of::<Vec3>() == 12 && align_of::<Vec3>() == 4);
        let n = points.len();
        let (mut vcap, mut tcap) = (
            self.positions.capacity().max(n.max(64)),
            self.triangles.capacity().max(2 * n.max(64)),
        );
        for _attempt in 0..3 {
            self.positions.resize(vcap, [0.0; 3]);
            self.normals.resize(vcap, [0.0; 3]);
            self.triangles.resize(tcap, [0; 3]);
            let mut out = MeshOutC {
                positions: self.positions.as_mut_ptr(),
                normals: self.normals.as_mut_ptr(),
                vertex_capacity: vcap,
                triangles: self.triangles.as_mut_ptr(),
                triangle_capacity: tcap,
                n_vertices: 0,
                n_normals: 0,
                n_triangles: 0,
            };
            let f = self.vt.reconstruct;
            let h = self.handle.ptr;
            // SAFETY: live handle used through &mut self; `points` holds n packed Vec3s and
            // the output arrays their capacities, alive for the call.
            let done = call(
                &self.handle.path,
                &self.handle.name,
                "reconstruct",
                |e, l| unsafe { f(h, points.as_ptr().cast(), n, spacing, &mut out, e, l) },
            )?;
            match done {
                Done::Ok => return self.checked(&out),
                Done::TooSmall => {
                    vcap = out.n_vertices.max(out.n_normals).max(vcap);
                    tcap = out.n_triangles.max(tcap);
                }
            }
        }
        Err(self.bad("reconstruct asked for larger buffers three times".into()))
    }

    fn checked(&self, out: &MeshOutC) -> Result<Mesh> {
        let (nv, nt) = (out.n_vertices, out.n_triangles);
        if nv > self.positions.len() || nt > self.triangles.len() {
            return Err(self.bad(format!(
                "reconstruct claims {nv} vertices and {nt} triangles in room for {} and {}",
                self.positions.len(),
                self.triangles.len()
            )));
        }
        if out.n_normals != nv {
            return Err(self.bad(format!(
                "reconstruct returned {} normals for {nv} vertices",
                out.n_normals
            )));
        }
        let (pos, nrm, tri) = (
            &self.positions[..nv],
            &self.normals[..nv],
            &self.triangles[..nt],
        );
        if let Some(i) = pos.iter().position(|p| !finite3(p)) {
            return Err(self.bad(format!("vertex {i} is not finite ({:?})", pos[i])));
        }
        if let Some(i) = nrm.iter().position(|v| {
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            !(l - 1.0).abs().lt(&1e-3)
        }) {
            return Err(self.bad(format!("normal {i} is not a unit vector ({:?})", nrm[i])));
        }
        if let Some(t) = tri.iter().position(|t| t.iter().any(|&k| k as usize >= nv)) {
            return Err(self.bad(format!(
                "triangle {t} ({:?}) indexes past the {nv} vertices",
                tri[t]
            )));
        }
        Ok(Mesh {
            positions: pos.iter().copied().map(Vec3::from_array).collect(),
            normals: Some(nrm.iter().copied().map(Vec3::from_array).collect()),
            triangles: tri.to_vec(),
            ..Mesh::default()
        })
    }

    fn bad(&self, message: String) -> Error {
        plugin_error(
            &self.handle.path,
            format!("{} (surface): {message}", self.handle.name),
        )
    }
}
