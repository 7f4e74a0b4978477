//! Which mesh format a file is in, from its content first and its extension second.
//!
//! Content decides where the file says what it is (PLY's `ply` line, a binary STL whose size
//! matches its triangle count, an ASCII STL's `solid`), because extensions lie (`.STL`, files
//! saved as `.txt`); the extension decides otherwise, and an OBJ without one is recognised by
//! its records. Anything else is refused with the list of formats that load.

use spherode_core::{Error, Location, Result};
use std::path::Path;

/// The mesh formats [`crate::load_mesh`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ (text).
    Obj,
    /// STL, binary or ASCII.
    Stl,
    /// PLY with vertex and face elements, ASCII or binary.
    Ply,
}

/// The formats named in the error for a file that is none of them.
pub const SUPPORTED_MESH_FORMATS: &str =
    "OBJ (.obj), STL (.stl, binary or ASCII), PLY (.ply, with a face element)";

impl MeshFormat {
    /// The format of `bytes`, the content of `path`.
    pub fn detect(path: &Path, bytes: &[u8]) -> Result<MeshFormat> {
        if bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n") {
            return Ok(MeshFormat::Ply);
        }
        if binary_stl_size_matches(bytes) || looks_like_ascii_stl(bytes) {
            return Ok(MeshFormat::Stl);
        }
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("obj") => return Ok(MeshFormat::Obj),
            Some("stl") => return Ok(MeshFormat::Stl),
            Some("ply") => return Ok(MeshFormat::Ply),
            _ => {}
        }
        if looks_like_obj(bytes) {
            return Ok(MeshFormat::Obj);
        }
        let what = match ext {
            Some(e) => format!("'.{e}' files are not a mesh format spherode reads"),
            None => "not a mesh format spherode recognises".to_string(),
        };
        Err(Error::parse(
            Location::file(path),
            format!("{what}; supported: {SUPPORTED_MESH_FORMATS}"),
        ))
    }
}

/// True when `bytes` is exactly an 80-byte header, a triangle count and 50 bytes per triangle.
pub(crate) fn binary_stl_size_matches(bytes: &[u8]) -> bool {
    binary_stl_count(bytes).is_some_and(|n| bytes.len() as u64 == 84 + 50 * n as u64)
}

/// The triangle count a binary STL header announces.
pub(crate) fn binary_stl_count(bytes: &[u8]) -> Option<u32> {
    let count: [u8; 4] = bytes.get(80..84)?.try_into().ok()?;
    Some(u32::from_le_bytes(count))
}

/// True for text that starts with `solid` and goes on with `facet` (or `endsolid`): binary STL
/// headers often start with `solid` too, but what follows is binary.
pub(crate) fn looks_like_ascii_stl(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(512)];
    let has = |word: &[u8]| head.windows(word.len()).any(|w| w == word);
    head.starts_with(b"solid") && head.is_ascii() && (has(b"facet") || has(b"endsolid"))
}

/// True for text whose first records include OBJ's `v` (vertex) lines.
fn looks_like_obj(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(4096)];
    let Ok(text) = std::str::from_utf8(head) else {
        return false;
    };
    text.lines()
        .map(str::trim_start)
        .any(|l| l.starts_with("v ") || l.starts_with("v\t"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn detect(name: &str, bytes: &[u8]) -> Result<MeshFormat> {
        MeshFormat::detect(Path::new(name), bytes)
    }

    #[test]
    fn content_wins_over_extension_then_extension_decides() {
        let mut binary = vec![0u8; 84 + 50];
        binary[..11].copy_from_slice(b"solid named");
        binary[80] = 1;
        assert_eq!(detect("x.obj", &binary).unwrap(), MeshFormat::Stl);
        assert_eq!(
            detect("x", b"ply\nformat ascii 1.0\n").unwrap(),
            MeshFormat::Ply
        );
        assert_eq!(
            detect("x.txt", b"solid s\nfacet normal").unwrap(),
            MeshFormat::Stl
        );
        assert_eq!(detect("x.STL", &binary[..90]).unwrap(), MeshFormat::Stl);
        assert_eq!(detect("x.ply", b"junk").unwrap(), MeshFormat::Ply);
        assert_eq!(detect("x", b"# c\nv 0 0 0\n").unwrap(), MeshFormat::Obj);
    }

    #[test]
    fn unknown_formats_name_the_file_and_the_supported_ones() {
        let e = detect("dir/model.off", b"OFF\n3 1 0\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("dir/model.off:") && e.contains("'.off'"),
            "{e}"
        );
        assert!(
            e.contains("OBJ") && e.contains("STL") && e.contains("PLY"),
            "{e}"
        );
        let e = detect("blob", &[0xff, 0, 1]).unwrap_err().to_string();
        assert!(e.starts_with("blob:") && e.contains("supported"), "{e}");
    }
}
