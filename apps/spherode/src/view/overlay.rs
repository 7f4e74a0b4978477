//! The overlay's text: per view, its label and live figures; along the bottom, the frame
//! rate, the keys, the command line being typed and the last notice.

use super::layout::Rect;
use super::snapshot::{RunState, Snapshot};
use super::text::{Corner, Line, Panel};

const WHITE: [u8; 3] = [235, 235, 235];
const LABEL: [u8; 3] = [255, 214, 90];
const NOTICE: [u8; 3] = [140, 200, 255];
const ERROR: [u8; 3] = [255, 110, 100];

/// What a view is drawn with, for its overlay.
pub struct Look<'a> {
    /// The renderer actually used.
    pub renderer: &'a str,
    /// The colouring.
    pub colouring: &'a str,
    /// Whether walls are drawn.
    pub walls: bool,
    /// Drawn from the solver's own buffers on the device (no particle copied to the host).
    pub on_device: bool,
    /// Replaces "paused" in the state line when the window paces the steps (lockstep).
    pub pace: Option<String>,
}

/// Thousands separated by commas, as the rest of the CLI prints counts.
fn count(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The panel of one view.
pub fn view_panel(rect: Rect, label: Option<&str>, snap: Option<&Snapshot>, look: &Look) -> Panel {
    let mut lines: Vec<Line> = Vec::new();
    if let Some(l) = label {
        lines.push((l.to_string(), LABEL));
    }
    match snap {
        None => lines.push(("building the world ...".into(), WHITE)),
        Some(s) => {
            let f = &s.figures;
            let state = match &s.state {
                RunState::Running => "running",
                RunState::Paused => look.pace.as_deref().unwrap_or("paused"),
                RunState::Finished => "end of run (Backspace restarts)",
                RunState::Failed(_) => "stopped",
            };
            lines.push((
                format!(
                    "t = {:.4} s   step {}   dt {:.2e} s   {state}",
                    f.time, f.steps, f.dt
                ),
                WHITE,
            ));
            let m = &f.ms;
            lines.push((
                format!(
                    "{:.2} ms/step: neighbors {:.2}, density {:.2}, forces {:.2}, pressure {:.2}, integrate {:.2}, erosion {:.2}",
                    m.total, m.neighbors, m.density, m.forces, m.pressure, m.integrate, m.erosion
                ),
                WHITE,
            ));
            lines.push((
                format!(
                    "fluid {}   solid {}   sediment {}   walls {}",
                    count(f.fluid),
                    count(f.solid),
                    count(f.sediment),
                    count(f.boundary)
                ),
                WHITE,
            ));
            lines.push((
                format!(
                    "pressure solver {} iterations (+{} divergence)   density error {:.3} %",
                    f.pressure_iterations,
                    f.divergence_iterations,
                    100.0 * f.density_error
                ),
                WHITE,
            ));
            if let RunState::Failed(msg) = &s.state {
                lines.push((clip(msg), ERROR));
            }
            if let Some(n) = &s.notice {
                lines.push((clip(n), NOTICE));
            }
        }
    }
    lines.push((
        format!(
            "renderer {}{}   colour by {}   walls {}",
            look.renderer,
            if look.on_device {
                " (on the device)"
            } else {
                ""
            },
            look.colouring,
            if look.walls { "shown" } else { "hidden" }
        ),
        WHITE,
    ));
    Panel {
        area: rect,
        corner: Corner::TopLeft,
        size: 14,
        lines,
    }
}

/// The footer: frames per second and what the last one took to paint, the keys, the command
/// line being typed and the last notice.
pub fn footer_panel(
    window: Rect,
    (fps, paint_ms): (f64, f64),
    typing: Option<&str>,
    notice: Option<&str>,
) -> Panel {
    let mut lines: Vec<Line> = Vec::new();
    if let Some(n) = notice {
        lines.push((clip(n), NOTICE));
    }
    match typing {
        Some(t) => lines.push((format!(":{t}_"), LABEL)),
        None => lines.push((
            format!(
                "{fps:.1} fps ({paint_ms:.0} ms a frame)   space pause  . step  r renderer  c colour  b walls  s screenshot  \
                 Backspace restart  : command  Esc quit   drag orbit, right-drag pan, wheel zoom"
            ),
            WHITE,
        )),
    }
    Panel {
        area: window,
        corner: Corner::BottomLeft,
        size: 13,
        lines,
    }
}

/// A message cut to one readable line.
fn clip(s: &str) -> String {
    const MAX: usize = 140;
    let one = s.replace('\n', " ");
    if one.chars().count() <= MAX {
        one
    } else {
        format!("{}...", one.chars().take(MAX).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_group_thousands() {
        assert_eq!(count(0), "0");
        assert_eq!(count(1234), "1,234");
        assert_eq!(count(32768), "32,768");
        assert_eq!(count(1000000), "1,000,000");
    }
}
