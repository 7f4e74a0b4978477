//! PNG frames on disk.

use spherode_core::atomic_file::write_atomic;
use spherode_core::{Error, Image, Location, Result};
use std::path::Path;

/// Writes `image` as an 8-bit RGBA PNG, atomically (a killed run leaves no torn frame).
pub fn write_png(path: &Path, image: &Image) -> Result<()> {
    let expected = image.width as usize * image.height as usize * 4;
    if image.width == 0 || image.height == 0 || image.rgba.len() != expected {
        return Err(Error::Input(format!(
            "{}: image {}x{} with {} bytes cannot be written as PNG",
            path.display(),
            image.width,
            image.height,
            image.rgba.len()
        )));
    }
    write_atomic(path, |w| {
        let mut enc = png::Encoder::new(w, image.width, image.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(std::io::Error::other)?;
        writer
            .write_image_data(&image.rgba)
            .map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    })
}

/// Reads any 8-bit or 16-bit PNG as RGBA8 (for assembling videos and for tests).
pub fn read_png(path: &Path) -> Result<Image> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let bad = |e: png::DecodingError| Error::parse(Location::file(path), format!("bad PNG: {e}"));
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().map_err(bad)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| Error::parse(Location::file(path), "PNG too large to decode"))?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf).map_err(bad)?;
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf
            .chunks(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        png::ColorType::GrayscaleAlpha => buf
            .chunks(2)
            .flat_map(|c| [c[0], c[0], c[0], c[1]])
            .collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        png::ColorType::Indexed => {
            return Err(Error::parse(
                Location::file(path),
                "indexed PNG was not expanded",
            ));
        }
    };
    Ok(Image {
        width: info.width,
        height: info.height,
        rgba,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trips() {
        let dir = std::env::temp_dir().join(format!("spherode-png-{}", std::process::id()));
        let path = dir.join("a.png");
        let mut img = Image::filled(5, 3, [10, 20, 30, 255]).unwrap();
        img.rgba[4] = 200;
        write_png(&path, &img).unwrap();
        assert_eq!(read_png(&path).unwrap(), img);
        let bad = Image {
            width: 2,
            height: 2,
            rgba: vec![0; 3],
        };
        assert!(write_png(&path, &bad).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
