//! Screenshots of the live viewer: the frame as a PNG, and beside it a JSON sidecar with
//! every view's label and live figures, so scripts and tests read the numbers instead of
//! the pixels.

use super::layout::Rect;
use super::snapshot::Snapshot;
use serde::Serialize;
use spherode_core::Image;
use std::path::{Path, PathBuf};

/// One view as the sidecar records it.
#[derive(Serialize)]
pub struct ViewRecord<'a> {
    /// The variant's label (`None` for a single view).
    pub label: Option<&'a str>,
    /// Its rectangle in the frame: x, y, width, height.
    pub rect: Rect,
    /// The renderer actually used.
    pub renderer: &'a str,
    /// The colouring.
    pub colouring: &'a str,
    /// Whether walls were drawn.
    pub walls: bool,
    /// Whether the view was drawn from the solver's own buffers on the device.
    pub on_device: bool,
    /// The run's state (`running`, `paused`, `finished`, or `failed` with its message).
    pub state: Option<&'a super::snapshot::RunState>,
    /// The last notice (a restart, a rebuilt solver).
    pub notice: Option<&'a str>,
    /// The figures the overlay showed.
    pub figures: Option<&'a super::snapshot::Figures>,
}

impl<'a> ViewRecord<'a> {
    /// The record of a view showing `snap`.
    pub fn new(
        label: Option<&'a str>,
        rect: Rect,
        look: &super::overlay::Look<'a>,
        snap: Option<&'a Snapshot>,
    ) -> ViewRecord<'a> {
        ViewRecord {
            label,
            rect,
            renderer: look.renderer,
            colouring: look.colouring,
            walls: look.walls,
            on_device: look.on_device,
            state: snap.map(|s| &s.state),
            notice: snap.and_then(|s| s.notice.as_deref()),
            figures: snap.map(|s| &s.figures),
        }
    }
}

/// The sidecar of `png`: the same name with `.json`.
pub fn sidecar_path(png: &Path) -> PathBuf {
    png.with_extension("json")
}

/// Writes `image` to `path` and the sidecar beside it (both atomically).
pub fn save(path: &Path, image: &Image, sidecar: &serde_json::Value) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| anyhow::anyhow!("{}: {e}", dir.display()))?;
    }
    spherode_render::write_png(path, image)?;
    let text = serde_json::to_string_pretty(sidecar)?;
    spherode_core::atomic_file::write_bytes_atomic(&sidecar_path(path), text.as_bytes())?;
    Ok(())
}

/// A free name for an interactive screenshot in the current folder.
pub fn next_free_name() -> PathBuf {
    (1..10_000)
        .map(|k| PathBuf::from(format!("spherode_view_{k:03}.png")))
        .find(|p| !p.exists())
        .unwrap_or_else(|| PathBuf::from("spherode_view.png"))
}
