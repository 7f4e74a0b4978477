//! OBJ files to [`Mesh`]es through tobj.
//!
//! tobj triangulates polygons and gives one index per distinct (position, normal) corner, so
//! normals and colours line up with positions.

use crate::mesh_load::{finish_mesh, load_mesh};
use crate::obj_scan::scan_obj;
use glam::Vec3;
use spherode_core::{Error, Location, Mesh, Result};
use std::path::Path;

/// Loads a mesh file of any supported format: the same as [`load_mesh`], under the name
/// callers used before STL and PLY were read, so they take every format without a change.
pub fn load_obj(path: &Path) -> Result<Mesh> {
    load_mesh(path)
}

/// Parses OBJ text; `file` names it in errors and becomes the mesh's `source`.
///
/// Polygons are triangulated; a missing `.mtl` is ignored (samplers need no materials);
/// vertex normals (`vn`) and vertex colours (`v x y z r g b`) are kept when every vertex has
/// them. An empty file, a file without faces, a face naming a vertex that does not exist and
/// a NaN or infinite coordinate are errors naming the file and line.
pub fn parse_obj(text: &str, file: &Path) -> Result<Mesh> {
    scan_obj(text, file)?;
    // tobj's `merging`/`reordering` features add fields; another crate may enable them.
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let mut reader = std::io::Cursor::new(text.as_bytes());
    // Materials are irrelevant to sampling: never open the .mtl at all.
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| Error::parse(Location::file(file), format!("OBJ: {e}")))?;

    let mut mesh = Mesh {
        source: Some(file.to_path_buf()),
        ..Mesh::default()
    };
    let mut normals: Vec<Vec3> = Vec::new();
    let mut colors: Vec<[f32; 3]> = Vec::new();
    let mut all_normals = true;
    let mut all_colors = true;
    for model in &models {
        let m = &model.mesh;
        let base = mesh.positions.len() as u32;
        let count = m.positions.len() / 3;
        mesh.positions.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2])),
        );
        if m.normals.len() == count * 3 && count > 0 {
            normals.extend(
                m.normals
                    .chunks_exact(3)
                    .map(|n| Vec3::new(n[0], n[1], n[2])),
            );
        } else {
            all_normals = false;
        }
        if m.vertex_color.len() == count * 3 && count > 0 {
            colors.extend(m.vertex_color.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        } else {
            all_colors = false;
        }
        for tri in m.indices.chunks_exact(3) {
            mesh.triangles
                .push([base + tri[0], base + tri[1], base + tri[2]]);
        }
    }
    if all_normals && !normals.is_empty() {
        mesh.normals = Some(normals.into_iter().map(|n| n.normalize_or_zero()).collect());
    }
    if all_colors && !colors.is_empty() {
        mesh.colors = Some(colors);
    }
    finish_mesh(mesh, file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_are_triangulated_and_degenerates_counted() {
        let text = "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n\
                    f 1 2 3 4\nf 1 2 5\n";
        let m = parse_obj(text, Path::new("q.obj")).unwrap();
        assert_eq!(m.triangles.len(), 2);
        assert_eq!(m.skipped_degenerate, 1);
        assert!(m.normals.is_none() && m.colors.is_none());
    }

    #[test]
    fn normals_and_colors_are_read() {
        let text = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvn 0 0 2\nf 1//1 2//1 3//1\n";
        let m = parse_obj(text, Path::new("c.obj")).unwrap();
        assert_eq!(m.normals.as_ref().unwrap()[1], Vec3::Z);
        assert_eq!(m.colors.as_ref().unwrap()[2], [0.0, 0.0, 1.0]);
    }
}
