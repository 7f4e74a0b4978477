//! Checkpoints: the whole run state in one file, so `--resume` continues exactly.

use crate::metrics::Row;
use crate::{Error, Result};
use spherode_core::atomic_file::write_atomic;
use spherode_core::World;
use std::path::Path;

/// File name of the checkpoint inside a run's output folder.
pub const FILE: &str = "checkpoint.json";

/// Everything besides the pipeline that a resumed run needs; f32 values round-trip exactly
/// through serde_json's shortest representation, so resuming is bit-exact.
#[derive(serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    /// The world (particles, clock, dt).
    pub world: World,
    /// Next output frame number.
    pub next_frame: usize,
    /// Cumulative eroded mass (kg).
    pub eroded_mass: f64,
    /// Cumulative deposited mass (kg).
    pub deposited_mass: f64,
    /// Initial solid mass (kg), for the eroded fraction.
    pub initial_solid_mass: f64,
    /// Every metrics row written so far, so the resumed `metrics.csv` is whole.
    pub rows: Vec<Row>,
}

/// Writes `dir/checkpoint.json` atomically, so a run killed while saving keeps the last one.
pub fn save(dir: &Path, c: &Checkpoint) -> Result<()> {
    let path = dir.join(FILE);
    write_atomic(&path, |w| {
        serde_json::to_writer(w, c).map_err(std::io::Error::other)
    })?;
    Ok(())
}

/// Reads `dir/checkpoint.json`.
pub fn load(dir: &Path) -> Result<Checkpoint> {
    let path = dir.join(FILE);
    let text = match std::fs::read(&path) {
        Ok(t) => t,
        Err(source) => return Err(Error::NoCheckpoint { path, source }),
    };
    serde_json::from_slice(&text).map_err(|source| Error::CorruptCheckpoint { path, source })
}
