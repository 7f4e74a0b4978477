//! STL files (binary and ASCII) to [`Mesh`]es through stl_io.
//!
//! STL stores each triangle with its own three corners; stl_io welds corners with identical
//! coordinates back into shared vertices, which the volume sampler's closed-mesh check needs.
//! Two quirks of real files are handled before stl_io sees them: binary files whose header
//! starts with `solid` (stl_io would read them as ASCII) and ASCII files whose first line is a
//! bare `solid` (stl_io wants a name after it). A truncated binary file is reported with the
//! sizes that disagree, rather than as an early end of file.

use crate::mesh_format::{binary_stl_count, binary_stl_size_matches, looks_like_ascii_stl};
use crate::mesh_load::finish_mesh;
use glam::Vec3;
use spherode_core::{Error, Location, Mesh, Result};
use std::borrow::Cow;
use std::io::Cursor;
use std::path::Path;

/// Parses STL `bytes`; `file` names it in errors and becomes the mesh's `source`; the mesh
/// passes the checks every format's does.
pub fn parse_stl(bytes: &[u8], file: &Path) -> Result<Mesh> {
    let bad = |m: String| Error::parse(Location::file(file), m);
    let input: Cow<[u8]> = if looks_like_ascii_stl(bytes) && !binary_stl_size_matches(bytes) {
        match bytes.get(5) {
            Some(b' ') => Cow::Borrowed(bytes),
            _ => Cow::Owned([b"solid ", &bytes[5..]].concat()),
        }
    } else {
        check_binary_size(bytes).map_err(bad)?;
        let mut owned = bytes.to_vec();
        // The header is free text; blank it so no `solid` in it makes stl_io read ASCII.
        owned[..80].fill(b' ');
        Cow::Owned(owned)
    };
    let indexed =
        stl_io::read_stl(&mut Cursor::new(input.as_ref())).map_err(|e| bad(format!("STL: {e}")))?;
    let mesh = Mesh {
        positions: indexed.vertices.iter().map(|v| Vec3::from(v.0)).collect(),
        triangles: indexed
            .faces
            .iter()
            .map(|f| f.vertices.map(|i| i as u32))
            .collect(),
        source: Some(file.to_path_buf()),
        ..Mesh::default()
    };
    finish_mesh(mesh, file)
}

fn check_binary_size(bytes: &[u8]) -> std::result::Result<(), String> {
    let Some(count) = binary_stl_count(bytes) else {
        return Err(format!(
            "binary STL: {} bytes is shorter than the 84-byte header",
            bytes.len()
        ));
    };
    let need = 84 + 50 * count as u64;
    if (bytes.len() as u64) < need {
        return Err(format!(
            "truncated binary STL: the header announces {count} triangles ({need} bytes) but \
             the file has {} bytes",
            bytes.len()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: &str = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                       vertex 0 1 0\nendloop\nendfacet\n";

    #[test]
    fn ascii_with_a_bare_solid_line_is_read() {
        let text = format!("solid\n{TRI}{}endsolid\n", TRI.replace("0 1 0", "1 1 0"));
        let m = parse_stl(text.as_bytes(), Path::new("t.stl")).unwrap();
        assert_eq!(
            (m.positions.len(), m.triangles.len()),
            (4, 2),
            "corners are welded"
        );
    }

    #[test]
    fn short_and_truncated_binaries_say_what_is_missing() {
        let e = parse_stl(&[1u8; 20], Path::new("s.stl"))
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("s.stl:") && e.contains("84-byte header"),
            "{e}"
        );
        let mut b = vec![0u8; 84 + 50 + 10];
        b[80] = 2;
        let e = parse_stl(&b, Path::new("t.stl")).unwrap_err().to_string();
        assert!(
            e.contains("truncated") && e.contains("2 triangles (184 bytes)"),
            "{e}"
        );
    }
}
