//! Whether a window can be opened at all, asked before any work is done, so a headless
//! machine gets one clear message (and its own exit code) instead of a winit error.

use crate::exit::NoDisplay;

/// The message for a machine without a display: what to run instead.
const HINT: &str = "`spherode run PIPELINE.ron` simulates without a window, and \
`xvfb-run spherode view PIPELINE.ron --frames N --screenshot OUT.png` renders the viewer \
off-screen (scripted mode)";

/// Fails with [`NoDisplay`] when neither an X11 nor a Wayland display is named in the
/// environment.
pub fn require() -> anyhow::Result<()> {
    let set = |k: &str| std::env::var_os(k).is_some_and(|v| !v.is_empty());
    if set("DISPLAY") || set("WAYLAND_DISPLAY") || set("WAYLAND_SOCKET") {
        return Ok(());
    }
    Err(NoDisplay(format!(
        "spherode view needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set; {HINT}"
    ))
    .into())
}

/// The same error for a display that is named but cannot be opened.
pub fn unavailable(e: impl std::fmt::Display) -> anyhow::Error {
    NoDisplay(format!("cannot open a window ({e}); {HINT}")).into()
}
