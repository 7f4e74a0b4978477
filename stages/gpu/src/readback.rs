//! Copying a rendered texture back into a tightly packed RGBA8 buffer.

use crate::{checked, wait_idle, GpuContext};
use spherode_core::{Error, Image, Result};

/// Bytes per row of a texture copy for `width` RGBA8 pixels, rounded up to wgpu's
/// 256-byte `COPY_BYTES_PER_ROW_ALIGNMENT`.
pub fn padded_bytes_per_row(width: u32) -> u32 {
    let unpadded = width * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    unpadded.div_ceil(align) * align
}

/// Reads a 4-byte-per-texel colour texture (`Rgba8Unorm(Srgb)`) back into an [`Image`],
/// dropping the row padding that the copy requires.
pub fn read_texture_rgba8(ctx: &GpuContext, texture: &wgpu::Texture) -> Result<Image> {
    let (width, height) = (texture.width(), texture.height());
    let padded = padded_bytes_per_row(width);
    let size = padded as u64 * height as u64;
    let buffer = checked(ctx, "readback buffer", |d| {
        d.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        })
    })?;
    checked(ctx, "texture copy", |d| {
        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        enc.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            texture.size(),
        );
        ctx.queue.submit([enc.finish()]);
    })?;
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    wait_idle(ctx)?;
    rx.recv()
        .map_err(|_| Error::Gpu("readback: map callback never ran".into()))?
        .map_err(|e| Error::Gpu(format!("readback: mapping failed: {e}")))?;
    let view = buffer
        .get_mapped_range(..)
        .map_err(|e| Error::Gpu(format!("readback: {e}")))?;
    let row = width as usize * 4;
    let mut rgba = Vec::with_capacity(row * height as usize);
    for y in 0..height as usize {
        let start = y * padded as usize;
        rgba.extend_from_slice(&view[start..start + row]);
    }
    drop(view);
    buffer.unmap();
    Ok(Image {
        width,
        height,
        rgba,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_pad_to_256_bytes() {
        assert_eq!(padded_bytes_per_row(64), 256);
        assert_eq!(padded_bytes_per_row(65), 512);
        assert_eq!(padded_bytes_per_row(1), 256);
        assert_eq!(padded_bytes_per_row(1280), 5120);
    }
}
