//! A ParaView collection (`.pvd`) that lists a run's `.vtp` frames with their simulated times.
//!
//! Opening the frames one by one gives ParaView frame numbers for time; the collection gives it
//! the simulated seconds, so an adaptive time step or `export.every` does not distort the
//! animation. The file is rewritten whole (atomically) after every frame, so it is complete
//! however a run ends, and a resumed run keeps the entries written before its start.

use spherode_core::atomic_file::write_atomic;
use spherode_core::{Error, Location, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// One frame of a collection: its simulated time and its file, relative to the `.pvd`.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    /// Simulated time (s).
    pub time: f64,
    /// The `.vtp` file, relative to the collection's folder.
    pub file: String,
}

/// The frames written so far to one `.pvd` file.
#[derive(Debug, Clone)]
pub struct PvdSeries {
    path: PathBuf,
    entries: Vec<PvdEntry>,
}

impl PvdSeries {
    /// The series at `path`, starting from the entries already there (a resumed run), or empty.
    pub fn open(path: &Path) -> Result<Self> {
        let entries = if path.exists() {
            read_pvd(path)?
        } else {
            Vec::new()
        };
        Ok(PvdSeries {
            path: path.to_path_buf(),
            entries,
        })
    }

    /// The collection file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Records `file` at `time` and rewrites the collection. Entries at or after `time` are
    /// dropped first: they belong to a run this one replaces from that time on.
    pub fn add(&mut self, time: f64, file: &str) -> Result<()> {
        self.entries.retain(|e| e.time < time);
        self.entries.push(PvdEntry {
            time,
            file: file.to_string(),
        });
        write_atomic(&self.path, |out| {
            out.write_all(b"<?xml version=\"1.0\"?>\n")?;
            out.write_all(b"<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n")?;
            for e in &self.entries {
                writeln!(
                    out,
                    "<DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>",
                    e.time, e.file
                )?;
            }
            out.write_all(b"</Collection>\n</VTKFile>\n")
        })
    }
}

/// Reads the entries of a `.pvd` written by [`PvdSeries`] (one `DataSet` per line), in file
/// order; for resumed runs and for tests. Errors name the file and line.
pub fn read_pvd(path: &Path) -> Result<Vec<PvdEntry>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if !line.trim_start().starts_with("<DataSet") {
            continue;
        }
        let bad = |m: &str| Error::parse(Location::at(path, i + 1, None), m.to_string());
        let time = attribute(line, "timestep")
            .and_then(|t| t.parse::<f64>().ok())
            .ok_or_else(|| bad("DataSet without a numeric timestep"))?;
        let file = attribute(line, "file").ok_or_else(|| bad("DataSet without a file"))?;
        out.push(PvdEntry {
            time,
            file: file.to_string(),
        });
    }
    Ok(out)
}

fn attribute<'a>(line: &'a str, name: &str) -> Option<&'a str> {
    let start = line.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = line[start..].find('"')?;
    Some(&line[start..start + len])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_resumed_series_keeps_earlier_frames_and_replaces_later_ones() {
        let dir = std::env::temp_dir().join(format!("spherode-pvd-{}", std::process::id()));
        let path = dir.join("particles.pvd");
        let mut s = PvdSeries::open(&path).unwrap();
        for (t, f) in [(0.0, "a.vtp"), (0.5, "b.vtp"), (1.0, "c.vtp")] {
            s.add(t, f).unwrap();
        }
        let mut resumed = PvdSeries::open(&path).unwrap();
        resumed.add(0.5, "b2.vtp").unwrap();
        let files: Vec<String> = read_pvd(&path)
            .unwrap()
            .into_iter()
            .map(|e| e.file)
            .collect();
        assert_eq!(files, ["a.vtp", "b2.vtp"]);
        std::fs::write(&path, "<DataSet file=\"x.vtp\"/>\n").unwrap();
        let e = PvdSeries::open(&path).unwrap_err().to_string();
        assert!(
            e.contains("particles.pvd:1") && e.contains("timestep"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
