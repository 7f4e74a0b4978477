//! The window's frame in memory: each view's image copied into its rectangle, text drawn
//! over it, then handed to the surface (or saved as a screenshot).

use super::layout::Rect;
use spherode_core::Image;

/// An RGB frame (3 bytes a pixel, rows packed), as plotters draws text into it.
pub struct Canvas {
    /// Width (pixels).
    pub width: u32,
    /// Height (pixels).
    pub height: u32,
    /// The pixels.
    pub rgb: Vec<u8>,
}

impl Canvas {
    /// A frame filled with `background`.
    pub fn new(width: u32, height: u32, background: [u8; 3]) -> Canvas {
        let rgb = background.repeat(width as usize * height as usize);
        Canvas { width, height, rgb }
    }

    /// Copies `image` into `rect` (clipped to both).
    pub fn blit(&mut self, image: &Image, rect: Rect) {
        let (x0, y0, rw, rh) = rect;
        let w = rw.min(image.width).min(self.width.saturating_sub(x0));
        let h = rh.min(image.height).min(self.height.saturating_sub(y0));
        let (w, h) = (w as usize, h as usize);
        for y in 0..h {
            let s = y * image.width as usize * 4;
            let d = ((y0 as usize + y) * self.width as usize + x0 as usize) * 3;
            let (Some(src), Some(dst)) =
                (image.rgba.get(s..s + 4 * w), self.rgb.get_mut(d..d + 3 * w))
            else {
                continue;
            };
            for (o, i) in dst.chunks_exact_mut(3).zip(src.chunks_exact(4)) {
                o.copy_from_slice(&i[..3]);
            }
        }
    }

    /// Fills `rect` with one colour (a view with nothing to draw yet).
    pub fn fill(&mut self, rect: Rect, color: [u8; 3]) {
        let (x0, y0, rw, rh) = rect;
        let x1 = (x0 + rw).min(self.width) as usize;
        for y in y0..(y0 + rh).min(self.height) {
            let row = (y * self.width) as usize;
            let span = (row + x0 as usize) * 3..(row + x1) * 3;
            if let Some(dst) = self.rgb.get_mut(span) {
                for o in dst.chunks_exact_mut(3) {
                    o.copy_from_slice(&color);
                }
            }
        }
    }

    /// The frame as an opaque RGBA image.
    pub fn to_image(&self) -> Image {
        let mut rgba = Vec::with_capacity(self.rgb.len() / 3 * 4);
        for px in self.rgb.chunks_exact(3) {
            rgba.extend_from_slice(&[px[0], px[1], px[2], 255]);
        }
        Image {
            width: self.width,
            height: self.height,
            rgba,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blit_clips_and_lands_where_asked() {
        let mut c = Canvas::new(4, 3, [0, 0, 0]);
        let img = Image::filled(10, 10, [9, 8, 7, 255]).unwrap();
        c.blit(&img, (2, 1, 5, 5));
        let out = c.to_image();
        assert_eq!(out.pixel(0, 0), [0, 0, 0, 255]);
        assert_eq!(out.pixel(3, 2), [9, 8, 7, 255]);
        assert_eq!(out.pixel(1, 2), [0, 0, 0, 255]);
    }
}
