//! A perceptual colormap (viridis) for colouring particles by a scalar field.
//!
//! Viridis is perceptually uniform and reads correctly in greyscale and for colour-blind
//! viewers, unlike a rainbow map; eleven stops linearly interpolated are indistinguishable
//! from the full 256-entry table at splat sizes.

/// Matplotlib's viridis at t = 0, 0.1, ..., 1 (sRGB, 8-bit).
const VIRIDIS: [[u8; 3]; 11] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x24, 0x75],
    [0x41, 0x44, 0x87],
    [0x35, 0x5f, 0x8d],
    [0x2a, 0x78, 0x8e],
    [0x21, 0x91, 0x8c],
    [0x22, 0xa8, 0x84],
    [0x44, 0xbf, 0x70],
    [0x7a, 0xd1, 0x51],
    [0xbd, 0xdf, 0x26],
    [0xfd, 0xe7, 0x25],
];

/// The stops as sRGB in 0..1 (w unused), for shaders that interpolate them as
/// [`viridis`] does.
pub(crate) fn viridis_stops() -> [[f32; 4]; 11] {
    VIRIDIS.map(|c| {
        [
            c[0] as f32 / 255.0,
            c[1] as f32 / 255.0,
            c[2] as f32 / 255.0,
            0.0,
        ]
    })
}

/// Viridis at `t` in 0..1 (clamped; NaN maps to 0) as a linear RGB colour.
pub fn viridis(t: f32) -> [f32; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (VIRIDIS.len() - 1) as f32;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f32;
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let a = VIRIDIS[i][c] as f32 / 255.0;
        let b = VIRIDIS[i + 1][c] as f32 / 255.0;
        *o = crate::shading::srgb_to_linear(a + (b - a) * f);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn luminance(c: [f32; 3]) -> f32 {
        0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
    }

    #[test]
    fn lightness_rises_monotonically() {
        let mut last = -1.0;
        for i in 0..=100 {
            let l = luminance(viridis(i as f32 / 100.0));
            assert!(l > last, "viridis luminance must increase (at {i})");
            last = l;
        }
        assert_eq!(viridis(f32::NAN), viridis(0.0));
        assert_eq!(viridis(2.0), viridis(1.0));
    }
}
