//! Text in the frame: lines on a translucent panel, drawn by plotters with the DejaVu Sans
//! font shipped in `assets/fonts/` (the font `compare` labels its plots with).

use plotters::prelude::*;
use plotters::style::FontStyle;
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in, so registering it cannot fail at run time.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// One line of a panel and its colour.
pub type Line = (String, [u8; 3]);

/// Where a panel sits in its box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Corner {
    /// The box's top-left corner.
    TopLeft,
    /// The box's bottom-left corner.
    BottomLeft,
}

/// A panel of lines to draw inside the box `(x, y, w, h)` of the frame.
pub struct Panel {
    /// The box (pixels).
    pub area: (u32, u32, u32, u32),
    /// Which corner of the box the panel hugs.
    pub corner: Corner,
    /// Text height (pixels).
    pub size: u32,
    /// The lines, top to bottom.
    pub lines: Vec<Line>,
}

/// Draws `panels` into an RGB frame of `width` × `height` (3 bytes a pixel, rows packed);
/// text that does not fit is clipped, never an error.
pub fn draw(rgb: &mut [u8], width: u32, height: u32, panels: &[Panel]) {
    if rgb.len() != (width as usize) * (height as usize) * 3 || width == 0 || height == 0 {
        return;
    }
    register_font();
    let root = BitMapBackend::with_buffer(rgb, (width, height)).into_drawing_area();
    for panel in panels.iter().filter(|p| !p.lines.is_empty()) {
        let font = (FAMILY, panel.size as f64).into_font();
        let measure = TextStyle::from(font.clone());
        let line_h = panel.size as i32 + 4;
        let text_w = panel
            .lines
            .iter()
            .map(|(t, _)| {
                root.estimate_text_size(t, &measure)
                    .map_or(0, |(w, _)| w as i32)
            })
            .max()
            .unwrap_or(0);
        let (ax, ay, aw, ah) = panel.area;
        let pw = (text_w + 12).min(aw as i32);
        let ph = (line_h * panel.lines.len() as i32 + 8).min(ah as i32);
        let x0 = ax as i32 + 4;
        let y0 = match panel.corner {
            Corner::TopLeft => ay as i32 + 4,
            Corner::BottomLeft => (ay + ah) as i32 - ph - 4,
        };
        let _ = root.draw(&Rectangle::new(
            [(x0, y0), (x0 + pw, y0 + ph)],
            RGBAColor(0, 0, 0, 0.55).filled(),
        ));
        for (k, (text, c)) in panel.lines.iter().enumerate() {
            let style = font.clone().color(&RGBColor(c[0], c[1], c[2]));
            let _ = root.draw_text(text, &style, (x0 + 6, y0 + 4 + k as i32 * line_h));
        }
    }
    let _ = root.present();
}
