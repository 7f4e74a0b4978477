//! Checkpoints: the whole run state in one file, so `--resume` continues exactly, and one
//! that cannot lie: the file carries a hash of the resolved pipeline it was run with and a
//! hash of its own state, and every array is checked before a solver sees it.
//!
//! The file is `{"format":2,"step":N,"pipeline_hash":"…","content_hash":"…","state":{…}}`:
//! `content_hash` is FNV-1a 64 of the exact bytes of `state`, `pipeline_hash` FNV-1a 64 of
//! [`Pipeline::to_ron`] (see [`pipeline_hash`]), and `step` repeats the world's step.

use crate::metrics::Row;
use crate::{Error, Result};
use spherode_core::atomic_file::write_atomic;
use spherode_core::{Pipeline, World};
use std::io::Write;
use std::path::Path;

/// File name of the checkpoint inside a run's output folder.
pub const FILE: &str = "checkpoint.json";

/// The file layout written by this version.
pub const FORMAT: u32 = 2;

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
    /// FNV-1a 64 of the resolved pipeline's RON text ([`pipeline_hash`]) it was run with;
    /// kept in the file's header, not in its state.
    #[serde(skip)]
    pub pipeline_hash: Option<u64>,
}

/// FNV-1a, 64 bits: a small well-known hash, enough to tell a changed file from its own.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The hash a checkpoint records for pipeline `p`: FNV-1a 64 of its `to_ron()` text with the
/// run's length (`run.duration`, `run.max_steps`) left at their defaults, since a resumed run
/// may be made longer and stays the same run.
pub fn pipeline_hash(p: &Pipeline) -> u64 {
    let mut p = p.clone();
    let defaults = spherode_core::pipeline::RunSettings::default();
    p.run.duration = defaults.duration;
    p.run.max_steps = defaults.max_steps;
    fnv1a64(p.to_ron().as_bytes())
}

/// The `--set` keys a resumed run may take: how long it goes on, nothing that changes it.
pub const RESUME_KEYS: [&str; 2] = ["run.duration", "run.max_steps"];

#[derive(serde::Deserialize)]
struct Header {
    format: u32,
    step: u64,
    pipeline_hash: String,
    content_hash: String,
}

/// Writes `dir/checkpoint.json` atomically, so a run killed while saving keeps the last one.
pub fn save(dir: &Path, c: &Checkpoint) -> Result<()> {
    let path = dir.join(FILE);
    let state = serde_json::to_string(c)
        .map_err(|e| spherode_core::Error::io(&path, std::io::Error::other(e)))?;
    let pipeline = c
        .pipeline_hash
        .map(|h| format!("{h:016x}"))
        .unwrap_or_default();
    write_atomic(&path, |w| {
        write!(
            w,
            "{{\"format\":{FORMAT},\"step\":{},\"pipeline_hash\":\"{pipeline}\",\"content_hash\":\"{:016x}\",\"state\":{state}}}",
            c.world.step,
            fnv1a64(state.as_bytes())
        )
    })?;
    Ok(())
}

fn damaged(path: &Path, reason: impl Into<String>) -> Error {
    Error::DamagedCheckpoint {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Reads `dir/checkpoint.json`, refusing a file whose state does not match its content hash
/// or its step, or whose arrays are not all as long as `position` or hold non-finite or
/// far-away values.
pub fn load(dir: &Path) -> Result<Checkpoint> {
    let path = dir.join(FILE);
    let text = match std::fs::read(&path) {
        Ok(t) => t,
        Err(source) => return Err(Error::NoCheckpoint { path, source }),
    };
    let header: Header = serde_json::from_slice(&text).map_err(|source| {
        if serde_json::from_slice::<serde_json::Value>(&text).is_ok() {
            damaged(
                &path,
                format!("no format {FORMAT} header (written by another version of spherode?)"),
            )
        } else {
            Error::CorruptCheckpoint {
                path: path.clone(),
                source,
            }
        }
    })?;
    if header.format != FORMAT {
        return Err(damaged(
            &path,
            format!("format {} (this spherode reads {FORMAT})", header.format),
        ));
    }
    let state = state_bytes(&text).ok_or_else(|| damaged(&path, "no state"))?;
    let want = u64::from_str_radix(&header.content_hash, 16)
        .map_err(|_| damaged(&path, "its content hash is not a hex number"))?;
    if fnv1a64(state) != want {
        return Err(damaged(
            &path,
            "its contents do not match its content hash (edited or damaged)",
        ));
    }
    let mut c: Checkpoint =
        serde_json::from_slice(state).map_err(|source| Error::CorruptCheckpoint {
            path: path.clone(),
            source,
        })?;
    if c.world.step != header.step {
        return Err(damaged(
            &path,
            format!(
                "header step {} but the state is at step {}",
                header.step, c.world.step
            ),
        ));
    }
    c.pipeline_hash = match header.pipeline_hash.as_str() {
        "" => None,
        h => Some(
            u64::from_str_radix(h, 16)
                .map_err(|_| damaged(&path, "its pipeline hash is not a hex number"))?,
        ),
    };
    check_state(&c).map_err(|reason| damaged(&path, reason))?;
    Ok(c)
}

/// The exact bytes of the `state` value: after the first `,"state":` (the header before it
/// holds only numbers and hex strings) up to the file's closing brace.
fn state_bytes(text: &[u8]) -> Option<&[u8]> {
    let key = b",\"state\":";
    let start = text.windows(key.len()).position(|w| w == key)? + key.len();
    let end = text.iter().rposition(|&b| b == b'}')?;
    (end > start).then(|| &text[start..end])
}

/// Refuses `c` unless `p` (the pipeline it is to continue with) is the pipeline it was run
/// with, up to its length; `dir` is the run folder, named in the message.
pub fn check_pipeline(c: &Checkpoint, p: &Pipeline, dir: &Path) -> Result<()> {
    let path = dir;
    match c.pipeline_hash {
        Some(h) if h == pipeline_hash(p) => Ok(()),
        Some(_) => Err(Error::CheckpointPipeline {
            path: path.join(FILE),
            reason: "was written by a run of another pipeline than this folder's pipeline.ron"
                .into(),
        }),
        None => Err(Error::CheckpointPipeline {
            path: path.join(FILE),
            reason: "records no pipeline hash, so it cannot be matched to pipeline.ron".into(),
        }),
    }
}

/// The far-away bound for positions: `domain` grown by ten times its largest side plus 32
/// spacings (walls lie a few spacings outside it).
fn check_state(c: &Checkpoint) -> std::result::Result<(), String> {
    let w = &c.world;
    let p = &w.particles;
    let n = p.position.len();
    let lengths = [
        ("velocity", p.velocity.len()),
        ("acceleration", p.acceleration.len()),
        ("density", p.density.len()),
        ("pressure", p.pressure.len()),
        ("mass", p.mass.len()),
        ("phase", p.phase.len()),
        ("normal", p.normal.len()),
        ("psi", p.psi.len()),
        ("traction", p.traction.len()),
        ("sediment", p.sediment.len()),
        ("id", p.id.len()),
        ("depth", p.depth.len()),
    ];
    if !(p.psi_target.is_empty() || p.psi_target.len() == n) {
        return Err(format!(
            "particles.psi_target has {} entries for {n} positions",
            p.psi_target.len()
        ));
    }
    for (name, len) in lengths {
        if len != n {
            return Err(format!(
                "particles.{name} has {len} entries for {n} positions"
            ));
        }
    }
    if !(w.time.is_finite() && w.time >= 0.0) {
        return Err(format!("world.time is {}", w.time));
    }
    if !(w.dt.is_finite() && w.dt > 0.0) {
        return Err(format!("world.dt is {}", w.dt));
    }
    if !(w.spacing.is_finite() && w.spacing > 0.0) {
        return Err(format!("world.spacing is {}", w.spacing));
    }
    for (name, v) in [
        ("eroded_mass", c.eroded_mass),
        ("deposited_mass", c.deposited_mass),
        ("initial_solid_mass", c.initial_solid_mass),
    ] {
        if !v.is_finite() {
            return Err(format!("{name} is {v}"));
        }
    }
    let (lo, hi) = match &w.domain {
        Some(d) if d.min.is_finite() && d.max.is_finite() && !d.is_empty() => {
            let margin = 10.0 * (d.max - d.min).max_element() + 32.0 * w.spacing;
            (d.min - margin, d.max + margin)
        }
        Some(d) => return Err(format!("world.domain is {:?}..{:?}", d.min, d.max)),
        None => (glam::Vec3::splat(-1e6), glam::Vec3::splat(1e6)),
    };
    for (i, x) in p.position.iter().enumerate() {
        let x = glam::Vec3::from(*x);
        if !x.is_finite() || x.cmplt(lo).any() || x.cmpgt(hi).any() {
            return Err(format!(
                "particle {i} is at {x:?}, not finite or far outside the domain"
            ));
        }
    }
    let vectors = [
        ("velocity", &p.velocity),
        ("acceleration", &p.acceleration),
        ("normal", &p.normal),
        ("traction", &p.traction),
    ];
    for (name, a) in vectors {
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(format!("particles.{name}[{i}] is not finite"));
        }
    }
    let scalars = [
        ("density", &p.density),
        ("pressure", &p.pressure),
        ("mass", &p.mass),
        ("psi", &p.psi),
        ("sediment", &p.sediment),
        ("depth", &p.depth),
        ("psi_target", &p.psi_target),
    ];
    for (name, a) in scalars {
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(format!("particles.{name}[{i}] is not finite"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_reference_values() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn the_state_is_found_after_the_header() {
        let t =
            br#"{"format":2,"step":1,"pipeline_hash":"","content_hash":"0","state":{"a":{"b":1}}}"#;
        assert_eq!(state_bytes(t), Some(&br#"{"a":{"b":1}}"#[..]));
    }
}
