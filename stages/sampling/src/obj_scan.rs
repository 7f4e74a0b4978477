//! A light pass over OBJ text that finds the mistakes tobj reports without a line number.
//!
//! tobj says "face vertex out of bounds" or "position parse error" but not where. Users fix
//! files faster with `bunny.obj:1207: ...`, so before tobj parses, this scan checks every `v`
//! and `f` record and reports the first bad one with its 1-based line.

use spherode_core::error::quote;
use spherode_core::{Error, Location, Result};
use std::path::Path;

/// What the scan learned about the file, used to sanity-check tobj's result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct ScanSummary {
    /// `v` records.
    pub vertices: usize,
    /// `f` records.
    pub faces: usize,
}

/// Checks `text` (the content of `file`): coordinates must be finite numbers, face indices
/// must name existing vertices, and the file must hold vertices and faces.
pub(crate) fn scan_obj(text: &str, file: &Path) -> Result<ScanSummary> {
    let mut summary = ScanSummary::default();
    let mut pending_faces: Vec<(usize, i64)> = Vec::new();
    let mut any_content = false;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        any_content = true;
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("v") => {
                summary.vertices += 1;
                check_vertex(tokens, file, line_no)?;
            }
            Some("f") => {
                summary.faces += 1;
                let mut corners = 0;
                for tok in tokens {
                    corners += 1;
                    let index = parse_index(tok, file, line_no)?;
                    if index < 0 {
                        // Relative index: resolved against the vertices defined so far.
                        let resolved = summary.vertices as i64 + index;
                        if resolved < 0 {
                            return Err(out_of_range(file, line_no, index, summary.vertices));
                        }
                    } else {
                        pending_faces.push((line_no, index));
                    }
                }
                if corners < 3 {
                    return Err(Error::parse(
                        Location::at(file, line_no, None),
                        format!("face has {corners} vertices; a face needs at least 3"),
                    ));
                }
            }
            _ => {}
        }
    }
    if !any_content {
        return Err(Error::parse(
            Location::file(file),
            "empty OBJ file (no records)",
        ));
    }
    if summary.faces == 0 {
        return Err(Error::parse(
            Location::file(file),
            format!(
                "no faces: the file has {} vertices but no `f` records",
                summary.vertices
            ),
        ));
    }
    if let Some(&(line_no, index)) = pending_faces
        .iter()
        .find(|(_, idx)| *idx as usize > summary.vertices)
    {
        return Err(out_of_range(file, line_no, index, summary.vertices));
    }
    Ok(summary)
}

fn check_vertex<'a>(
    tokens: impl Iterator<Item = &'a str>,
    file: &Path,
    line_no: usize,
) -> Result<()> {
    let mut n = 0;
    for (k, tok) in tokens.enumerate() {
        n += 1;
        let value: f64 = tok.parse().map_err(|_| {
            Error::parse(
                Location::at(file, line_no, None),
                format!(
                    "vertex component {} is not a number: '{}'",
                    k + 1,
                    quote(tok)
                ),
            )
        })?;
        // Values beyond f32's range become infinite once stored, so they are refused too.
        if !value.is_finite() || !(value as f32).is_finite() {
            return Err(Error::parse(
                Location::at(file, line_no, None),
                format!("vertex component {} is not finite: '{}'", k + 1, quote(tok)),
            ));
        }
    }
    if n < 3 {
        return Err(Error::parse(
            Location::at(file, line_no, None),
            format!("vertex has {n} coordinates; expected x y z"),
        ));
    }
    Ok(())
}

fn parse_index(tok: &str, file: &Path, line_no: usize) -> Result<i64> {
    let first = tok.split('/').next().unwrap_or("");
    match first.parse::<i64>() {
        Ok(0) => Err(Error::parse(
            Location::at(file, line_no, None),
            "face index 0: OBJ indices start at 1",
        )),
        Ok(i) => Ok(i),
        Err(_) => Err(Error::parse(
            Location::at(file, line_no, None),
            format!("face vertex '{}' is not an index", quote(tok)),
        )),
    }
}

fn out_of_range(file: &Path, line_no: usize, index: i64, vertices: usize) -> Error {
    Error::parse(
        Location::at(file, line_no, None),
        format!("face references vertex {index}, but the file defines only {vertices} vertices"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(text: &str) -> Result<ScanSummary> {
        scan_obj(text, Path::new("t.obj"))
    }

    #[test]
    fn good_file_is_counted() {
        let s = scan("# tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf -3 -2 -1\n").unwrap();
        assert_eq!(
            s,
            ScanSummary {
                vertices: 3,
                faces: 2
            }
        );
    }

    #[test]
    fn bad_records_name_their_line() {
        let e = scan("v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.obj:3:"), "{e}");
        let e = scan("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.obj:4:") && e.contains("vertex 4"), "{e}");
        let e = scan("v 0 0 1e39\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("t.obj:1:") && e.contains("not finite"), "{e}");
        assert!(scan("\n# nothing\n")
            .unwrap_err()
            .to_string()
            .contains("empty"));
        assert!(scan("v 0 0 0\n")
            .unwrap_err()
            .to_string()
            .contains("no faces"));
    }
}
