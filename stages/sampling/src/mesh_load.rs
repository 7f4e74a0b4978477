//! One entry point for every mesh file, and the checks every format's mesh goes through.
//!
//! Callers (the CLI's `sample`, pipeline solids, benches) name a file and get a [`Mesh`];
//! which parser reads it is [`MeshFormat::detect`]'s business. Whatever the format, a mesh
//! leaves here with finite coordinates, no zero-area triangles (they would get no samples and
//! break normals; they are counted) and at least one triangle.

use crate::mesh_format::MeshFormat;
use crate::obj_load::parse_obj;
use crate::ply_load::parse_ply_mesh;
use crate::stl_load::parse_stl;
use spherode_core::{Error, Location, Mesh, Result};
use std::path::Path;

/// Loads an OBJ, STL (binary or ASCII) or PLY mesh, detected by content and extension.
///
/// Errors name the file (and line where the format has lines): a missing file, an
/// unsupported format (listing the supported ones), malformed or truncated content, a face
/// naming a vertex that does not exist, a NaN or infinite coordinate, no triangles.
pub fn load_mesh(path: &Path) -> Result<Mesh> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    parse_mesh(&bytes, path)
}

/// Parses the content of a mesh file; `file` picks the format with the content and names it
/// in errors.
pub fn parse_mesh(bytes: &[u8], file: &Path) -> Result<Mesh> {
    match MeshFormat::detect(file, bytes)? {
        MeshFormat::Obj => {
            let text = std::str::from_utf8(bytes).map_err(|e| {
                Error::parse(
                    Location::file(file),
                    format!("OBJ is text, but byte {} is not UTF-8", e.valid_up_to()),
                )
            })?;
            parse_obj(text, file)
        }
        MeshFormat::Stl => parse_stl(bytes, file),
        MeshFormat::Ply => parse_ply_mesh(bytes, file),
    }
}

/// The checks every parser's mesh goes through before it is handed out.
pub(crate) fn finish_mesh(mut mesh: Mesh, file: &Path) -> Result<Mesh> {
    let bad = |m: String| Error::parse(Location::file(file), m);
    if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(bad(format!(
            "vertex {i} has a non-finite coordinate: {:?}",
            mesh.positions[i]
        )));
    }
    if mesh.triangles.is_empty() {
        return Err(bad("the mesh has no triangles".into()));
    }
    drop_degenerate(&mut mesh);
    if mesh.triangles.is_empty() {
        return Err(bad(format!(
            "every one of the {} triangles has zero area",
            mesh.skipped_degenerate
        )));
    }
    Ok(mesh)
}

/// Removes zero-area triangles (repeated corners or collinear ones) and counts them in
/// `mesh.skipped_degenerate`. "Zero" is relative to the mesh size so units do not matter.
pub fn drop_degenerate(mesh: &mut Mesh) {
    let diag = mesh.bounds().size().length() as f64;
    let tiny = 1e-14 * diag * diag;
    let positions = &mesh.positions;
    let before = mesh.triangles.len();
    mesh.triangles.retain(|&[a, b, c]| {
        let p = |i: u32| positions[i as usize].as_dvec3();
        let (a, b, c) = (p(a), p(b), p(c));
        0.5 * (b - a).cross(c - a).length() > tiny
    });
    mesh.skipped_degenerate += before - mesh.triangles.len();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_format_goes_through_the_same_checks() {
        let nan = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
                   property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
                   end_header\n0 0 0\n1 1e39 0\n0 1 0\n3 0 1 2\n";
        let e = parse_mesh(nan.as_bytes(), Path::new("n.ply"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("n.ply:") && e.contains("vertex 1"), "{e}");
        let flat = nan.replace("1 1e39 0\n0 1 0", "1 0 0\n2 0 0");
        let e = parse_mesh(flat.as_bytes(), Path::new("f.ply"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("zero area"), "{e}");
        let mut empty = vec![0u8; 84];
        empty[..5].copy_from_slice(b"solid");
        let e = parse_mesh(&empty, Path::new("e.stl"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("e.stl:") && e.contains("no triangles"), "{e}");
        let e = parse_mesh(&[0xff, 0xfe, b'v'], Path::new("x.obj"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("x.obj:") && e.contains("UTF-8"), "{e}");
    }
}
