//! `hq_splat` blends neighbouring splats: a flat sampled plane shows no disc edges.

use spherode_core::{Camera, Image, Lighting};
use spherode_render::scenes::square_sheet;
use spherode_tests::render::{dump, registry, renderer};

/// Mean squared difference of horizontally adjacent pixels (green channel) in the central
/// region. A step between two shades costs the square of its height, the same change spread
/// over k pixels only 1/k of that, so disc edges raise it and blending lowers it.
fn roughness(img: &Image) -> f64 {
    let (w, h) = (img.width, img.height);
    let mut sum = 0.0;
    let mut n = 0;
    for y in h / 4..3 * h / 4 {
        for x in w / 4..3 * w / 4 {
            let a = img.pixel(x, y)[1] as f64;
            let b = img.pixel(x + 1, y)[1] as f64;
            sum += (a - b) * (a - b);
            n += 1;
        }
    }
    sum / n as f64
}

/// A cheap deterministic hash → 0..1, to give each splat its own shade.
fn noise(ix: usize, iy: usize) -> f32 {
    let mut h = (ix as u32).wrapping_mul(0x9E37_79B9) ^ (iy as u32).wrapping_mul(0x85EB_CA6B);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2C1B_3C6D);
    h ^= h >> 12;
    (h & 0xffff) as f32 / 65535.0
}

fn camera() -> Camera {
    // Oblique view of the plane z = 0 so splats are ellipses at varying depth.
    Camera {
        eye: glam::Vec3::new(0.0, -1.6, 2.2),
        target: glam::Vec3::ZERO,
        up: glam::Vec3::Y,
        fov_y_deg: 35.0,
        width: 128,
        height: 128,
        near: 0.5,
        far: 6.0,
    }
}

#[test]
fn hq_splat_shows_no_disc_edges_on_a_flat_plane() {
    let reg = registry();
    let Some(mut hq) = renderer(&reg, "hq_splat") else {
        return;
    };
    let mut plain = renderer(&reg, "splat").expect("splat exists where hq_splat does");
    let l = Lighting::default();
    let cam = camera();

    // Uniform plane: blending leaves it smooth (only the lighting gradient remains).
    let mut uniform = square_sheet(60, 1.5, 0.0, |_, _| [0.6, 0.6, 0.6]);
    uniform.radii.iter_mut().for_each(|r| *r *= 1.5);
    let img = hq.render(&uniform, &cam, &l).unwrap();
    dump("hq_uniform", &img);
    let smooth = roughness(&img);
    assert!(
        smooth < 1.0,
        "hq_splat on a uniform plane: roughness {smooth:.3}"
    );

    // Per-splat shades: opaque discs show their edges as steps; blending smooths them.
    // Splats several pixels wide, overlapping their neighbours as hq_splat expects.
    let mut speckled = square_sheet(24, 1.5, 0.0, |x, y| {
        [0.6; 3].map(|c| c * (0.7 + 0.6 * noise(x, y)))
    });
    speckled.radii.iter_mut().for_each(|r| *r *= 1.5);
    let a = hq.render(&speckled, &cam, &l).unwrap();
    let b = plain.render(&speckled, &cam, &l).unwrap();
    dump("hq_speckled", &a);
    dump("splat_speckled", &b);
    let (rh, rs) = (roughness(&a), roughness(&b));
    eprintln!("roughness: uniform hq {smooth:.3}; speckled hq {rh:.3}, splat {rs:.3}");
    assert!(
        rh < 0.5 * rs,
        "hq_splat roughness {rh:.3} should be well below splat's {rs:.3}"
    );
}
