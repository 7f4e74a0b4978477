//! Surface meshes as files Blender, ParaView and MeshLab open: OBJ (`v`, `vn`, `f a//a`) or
//! binary PLY (`x y z nx ny nz` floats per vertex, `vertex_indices` per face). Both go
//! through [`write_atomic`], so a killed run never leaves half a mesh.

use spherode_core::atomic_file::write_atomic;
use spherode_core::pipeline::SurfaceFormat;
use spherode_core::{Error, Mesh, Result};
use std::io::Write;
use std::path::Path;

/// Writes `mesh` to `path` in `format`, atomically. The mesh's normals are written when it
/// has one per vertex.
pub fn write_mesh(path: &Path, mesh: &Mesh, format: SurfaceFormat) -> Result<()> {
    let normals = match &mesh.normals {
        Some(n) if n.len() == mesh.positions.len() => Some(n.as_slice()),
        Some(n) => {
            return Err(Error::Input(format!(
                "{}: mesh has {} vertices but {} normals",
                path.display(),
                mesh.positions.len(),
                n.len()
            )))
        }
        None => None,
    };
    match format {
        SurfaceFormat::Obj => write_atomic(path, |w| write_obj(w, mesh, normals)),
        SurfaceFormat::Ply => write_atomic(path, |w| write_ply(w, mesh, normals)),
    }
}

/// The format a path's extension names (`.obj`, `.ply`, any case), if it names one.
pub fn format_of(path: &Path) -> Option<SurfaceFormat> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    ext.parse().ok()
}

fn write_obj(
    w: &mut impl Write,
    mesh: &Mesh,
    normals: Option<&[glam::Vec3]>,
) -> std::io::Result<()> {
    writeln!(
        w,
        "# written by spherode: {} vertices, {} triangles",
        mesh.positions.len(),
        mesh.triangles.len()
    )?;
    for p in &mesh.positions {
        writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
    }
    if let Some(normals) = normals {
        for n in normals {
            writeln!(w, "vn {} {} {}", n.x, n.y, n.z)?;
        }
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i as u64 + 1);
        if normals.is_some() {
            writeln!(w, "f {a}//{a} {b}//{b} {c}//{c}")?;
        } else {
            writeln!(w, "f {a} {b} {c}")?;
        }
    }
    Ok(())
}

fn write_ply(
    w: &mut impl Write,
    mesh: &Mesh,
    normals: Option<&[glam::Vec3]>,
) -> std::io::Result<()> {
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\ncomment written by spherode\nelement vertex {}\n\
         property float x\nproperty float y\nproperty float z\n",
        mesh.positions.len()
    )?;
    if normals.is_some() {
        write!(
            w,
            "property float nx\nproperty float ny\nproperty float nz\n"
        )?;
    }
    write!(
        w,
        "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        mesh.triangles.len()
    )?;
    for (i, p) in mesh.positions.iter().enumerate() {
        for v in p.to_array() {
            w.write_all(&v.to_le_bytes())?;
        }
        if let Some(n) = normals {
            for v in n[i].to_array() {
                w.write_all(&v.to_le_bytes())?;
            }
        }
    }
    for t in &mesh.triangles {
        w.write_all(&[3])?;
        for i in t {
            w.write_all(&i.to_le_bytes())?;
        }
    }
    Ok(())
}
