//! Where each variant's view sits in the window: one fills it, two stand side by side, three
//! or four share a 2 × 2 grid.

/// A view's rectangle in the window: x, y, width, height (pixels).
pub type Rect = (u32, u32, u32, u32);

/// The gap between views (pixels).
const GAP: u32 = 2;

/// The rectangles of `n` views (1 to 4) in a `width` × `height` window, row by row.
pub fn split(n: usize, width: u32, height: u32) -> Vec<Rect> {
    let (cols, rows) = match n {
        0 | 1 => (1, 1),
        2 => (2, 1),
        _ => (2, 2),
    };
    let cell_w = (width.saturating_sub(GAP * (cols - 1)) / cols).max(1);
    let cell_h = (height.saturating_sub(GAP * (rows - 1)) / rows).max(1);
    (0..n.max(1) as u32)
        .map(|k| {
            let (c, r) = (k % cols, k / cols);
            (c * (cell_w + GAP), r * (cell_h + GAP), cell_w, cell_h)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn views_tile_the_window_without_overlap() {
        assert_eq!(split(1, 640, 360), vec![(0, 0, 640, 360)]);
        let two = split(2, 642, 360);
        assert_eq!(two, vec![(0, 0, 320, 360), (322, 0, 320, 360)]);
        let four = split(4, 642, 362);
        assert_eq!(four[3], (322, 182, 320, 180));
        assert_eq!(split(3, 100, 100).len(), 3);
    }
}
