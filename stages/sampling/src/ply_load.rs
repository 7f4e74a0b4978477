//! PLY meshes (a `vertex` and a `face` element, ASCII or binary) to [`Mesh`]es via ply-rs-bw.
//!
//! Vertices need `x y z` of any numeric type; `nx ny nz` and `red green blue` (0..255
//! integers or 0..1 floats) are kept when all three are there. Faces are index lists
//! (`vertex_indices`, or `vertex_index` as older exporters write) and polygons are split
//! into fans. A PLY without faces is a point cloud: it is refused with that said, since a
//! sampler cannot work without triangles.

use crate::mesh_load::finish_mesh;
use glam::Vec3;
use ply_rs_bw::parser::{ParseError, Parser, Reader};
use ply_rs_bw::ply::{
    DefaultElement, ElementDef, Header, Property, PropertyAccess, PropertyAccessResult,
};
use spherode_core::{Error, Location, Mesh, Result};
use std::io::Cursor;
use std::path::Path;

#[derive(Debug, Default)]
struct PlyVertex {
    position: [f32; 3],
    normal: [f32; 3],
    color: [f32; 3],
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        Self::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let (slot, k, value) = match name {
            "x" | "y" | "z" => (&mut self.position, axis(name), property.to_f32_lossy()),
            "nx" | "ny" | "nz" => (&mut self.normal, axis(&name[1..]), property.to_f32_lossy()),
            "red" | "green" | "blue" => {
                let k = ["red", "green", "blue"].iter().position(|&c| c == name);
                let value = property.to_u8_color_lossy().map(|c| c as f32 / 255.0);
                (&mut self.color, k.expect("matched above"), value)
            }
            _ => return PropertyAccessResult::Ignored,
        };
        match value {
            Some(v) => {
                slot[k] = v;
                PropertyAccessResult::Set
            }
            None => PropertyAccessResult::UnsupportedType,
        }
    }
}

fn axis(name: &str) -> usize {
    match name {
        "x" => 0,
        "y" => 1,
        _ => 2,
    }
}

#[derive(Debug, Default)]
struct PlyFace {
    /// Corner indices; `None` when the list held negative or non-integer values.
    corners: Option<Vec<u32>>,
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        Self::default()
    }

    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        if !is_index_list(name) {
            return PropertyAccessResult::Ignored;
        }
        self.corners = property.to_u32_list();
        PropertyAccessResult::Set
    }
}

fn is_index_list(name: &str) -> bool {
    name == "vertex_indices" || name == "vertex_index"
}

/// Parses PLY `bytes`; `file` names it in errors and becomes the mesh's `source`; the mesh
/// passes the checks every format's does.
pub fn parse_ply_mesh(bytes: &[u8], file: &Path) -> Result<Mesh> {
    let bad = |m: String| Error::parse(Location::file(file), m);
    let from_parser = |e: ParseError| {
        let location = match e.line() {
            Some(line) => Location::at(file, line, None),
            None => Location::file(file),
        };
        Error::parse(location, format!("PLY: {e}"))
    };
    let mut reader = Reader::new(Cursor::new(bytes));
    let header = Parser::<PlyVertex>::new()
        .read_header(&mut reader)
        .map_err(from_parser)?;
    let vertex_def = header
        .elements
        .get("vertex")
        .ok_or_else(|| bad("PLY has no vertex element".into()))?;
    for p in ["x", "y", "z"] {
        if !vertex_def.properties.contains_key(p) {
            return Err(bad(format!(
                "PLY vertex element has no '{}' property",
                spherode_core::error::quote(p)
            )));
        }
    }
    let Some(face_def) = header.elements.get("face") else {
        return Err(bad(format!(
            "PLY has {} vertices but no face element: a point cloud, not a mesh",
            vertex_def.count
        )));
    };
    if !face_def.properties.keys().any(|k| is_index_list(k)) {
        return Err(bad(
            "PLY face element has no vertex_indices (or vertex_index) list".into(),
        ));
    }
    let (vertices, faces) = read_elements(&mut reader, &header).map_err(from_parser)?;
    let mut mesh = Mesh {
        positions: vertices.iter().map(|v| Vec3::from(v.position)).collect(),
        source: Some(file.to_path_buf()),
        ..Mesh::default()
    };
    let has = |names: [&str; 3]| names.iter().all(|n| vertex_def.properties.contains_key(*n));
    if has(["nx", "ny", "nz"]) {
        let n = vertices
            .iter()
            .map(|v| Vec3::from(v.normal).normalize_or_zero());
        mesh.normals = Some(n.collect());
    }
    if has(["red", "green", "blue"]) {
        mesh.colors = Some(vertices.iter().map(|v| v.color).collect());
    }
    for (i, face) in faces.iter().enumerate() {
        let corners = face.corners.as_ref().ok_or_else(|| {
            bad(format!(
                "face {i}: vertex indices must be non-negative integers"
            ))
        })?;
        if corners.len() < 3 {
            return Err(bad(format!(
                "face {i} has {} corners; a face needs at least 3",
                corners.len()
            )));
        }
        if let Some(&k) = corners.iter().find(|&&k| k as usize >= vertices.len()) {
            return Err(bad(format!(
                "face {i} references vertex {k}, but the file has only {} vertices",
                vertices.len()
            )));
        }
        for w in corners[1..].windows(2) {
            mesh.triangles.push([corners[0], w[0], w[1]]);
        }
    }
    if mesh.triangles.is_empty() {
        return Err(bad("PLY has a face element but no faces".into()));
    }
    finish_mesh(mesh, file)
}

/// Reads every element in header order (the payload is sequential), keeping vertices and
/// faces and skipping the rest (edges, materials, ...).
fn read_elements(
    reader: &mut Reader<Cursor<&[u8]>>,
    header: &Header,
) -> std::result::Result<(Vec<PlyVertex>, Vec<PlyFace>), ParseError> {
    let (mut vertices, mut faces) = (Vec::new(), Vec::new());
    for (name, def) in &header.elements {
        let def: &ElementDef = def;
        match name.as_str() {
            "vertex" => vertices = Parser::new().read_payload_for_element(reader, def, header)?,
            "face" => faces = Parser::new().read_payload_for_element(reader, def, header)?,
            _ => {
                Parser::<DefaultElement>::new().read_payload_for_element(reader, def, header)?;
            }
        }
    }
    Ok((vertices, faces))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Mesh> {
        parse_ply_mesh(text.as_bytes(), Path::new("m.ply"))
    }

    const HEAD: &str = "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\n\
                        property double y\nproperty double z\nproperty uchar red\n\
                        property uchar green\nproperty uchar blue\n";

    #[test]
    fn quads_become_fans_and_colours_are_kept() {
        let text = format!(
            "{HEAD}element face 1\nproperty list uchar int vertex_index\nend_header\n\
             0 0 0 255 0 0\n1 0 0 0 255 0\n1 1 0 0 0 255\n0 1 0 0 0 0\n4 0 1 2 3\n"
        );
        let m = parse(&text).unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.colors.unwrap()[1], [0.0, 1.0, 0.0]);
        assert!(m.normals.is_none());
    }

    #[test]
    fn bad_faces_name_the_face() {
        let face = |list: &str| {
            format!(
                "{HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n\
                 0 0 0 0 0 0\n1 0 0 0 0 0\n1 1 0 0 0 0\n0 1 0 0 0 0\n{list}\n"
            )
        };
        let e = parse(&face("3 0 1 9")).unwrap_err().to_string();
        assert!(e.starts_with("m.ply:") && e.contains("vertex 9"), "{e}");
        let e = parse(&face("3 0 -1 2")).unwrap_err().to_string();
        assert!(e.contains("face 0") && e.contains("non-negative"), "{e}");
        let e = parse(&face("2 0 1")).unwrap_err().to_string();
        assert!(e.contains("2 corners"), "{e}");
    }
}
