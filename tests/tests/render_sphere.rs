//! A sphere sampled with normals, through every renderer: coverage of its silhouette,
//! shading that follows n·l, and agreement between the software and GPU splat renderers.

use glam::Vec3;
use spherode_core::{Camera, Image, Lighting};
use spherode_render::scenes::{fibonacci_sphere, front_camera};
use spherode_render::{encode_pixel, srgb_to_linear};
use spherode_tests::render::{dump, registry, renderer, ALL};

const R: f32 = 1.0;
const N: usize = 6000;
const SIZE: u32 = 128;

fn camera() -> Camera {
    front_camera(4.0, R, 40.0, SIZE, SIZE)
}

/// Distance from the sphere's centre (the origin) to the view ray through pixel (x, y),
/// and the ray itself (origin, unit direction) in world space.
fn ray(cam: &Camera, x: u32, y: u32) -> (f32, Vec3, Vec3) {
    let th = (cam.fov_y_deg.to_radians() * 0.5).tan();
    let a = ((x as f32 + 0.5) / cam.width as f32 * 2.0 - 1.0) * th * cam.width as f32
        / cam.height as f32;
    let b = (1.0 - (y as f32 + 0.5) / cam.height as f32 * 2.0) * th;
    let dir = Vec3::new(a, b, -1.0).normalize(); // camera looks down −z with y up
    let to_c = -cam.eye;
    let along = to_c.dot(dir);
    ((to_c - dir * along).length(), cam.eye, dir)
}

#[test]
fn sphere_renders_as_a_filled_disc_in_every_renderer() {
    let reg = registry();
    let splats = fibonacci_sphere(N, Vec3::ZERO, R, [0.8, 0.5, 0.3]);
    let r = splats.radii[0];
    let cam = camera();
    let l = Lighting::default();
    let bg = encode_pixel(l.background);
    let pixel = 2.0 * (cam.fov_y_deg.to_radians() * 0.5).tan() * 4.0 / SIZE as f32;
    for name in ALL {
        let Some(mut rend) = renderer(&reg, name) else {
            continue;
        };
        let img = rend.render(&splats, &cam, &l).unwrap();
        dump(&format!("sphere_{name}"), &img);
        let (mut inside, mut hit, mut outside_hits) = (0, 0, 0);
        for y in 0..SIZE {
            for x in 0..SIZE {
                let (d, _, _) = ray(&cam, x, y);
                let on = img.pixel(x, y) != bg;
                if d < R - pixel {
                    inside += 1;
                    hit += on as usize;
                } else if d > R + r + pixel && on {
                    // Rim discs may stick out by their radius; nothing may appear beyond it.
                    outside_hits += 1;
                }
            }
        }
        let coverage = hit as f64 / inside as f64;
        eprintln!(
            "{name}: coverage {:.3}% of {inside} px, {outside_hits} outside",
            coverage * 100.0
        );
        assert!(inside > 3000, "{name}: silhouette too small ({inside} px)");
        assert!(
            coverage >= 0.99,
            "{name}: covered {:.2}% of the silhouette",
            coverage * 100.0
        );
        assert_eq!(
            outside_hits, 0,
            "{name}: {outside_hits} pixels drawn outside the silhouette"
        );
    }
}

/// Splat renderers shade with the sampled surface's normals, so their brightness follows the
/// sphere's n·l; `sphere_impostor` shades each point's own little sphere (a bumpy surface by
/// design) and is left out.
#[test]
fn brightness_follows_n_dot_l() {
    let reg = registry();
    let albedo = 0.8;
    let splats = fibonacci_sphere(N, Vec3::ZERO, R, [albedo; 3]);
    let cam = camera();
    let key = Vec3::new(0.5, 0.6, 0.8).normalize();
    let l = Lighting {
        background: [0.0; 3],
        key_direction: key,
        key_intensity: 1.0,
        headlight_intensity: 0.0,
        ambient: 0.0,
        specular: 0.0,
        shininess: 1.0,
    };
    for name in ALL {
        let Some(mut rend) = renderer(&reg, name) else {
            continue;
        };
        if name == "sphere_impostor" {
            continue;
        }
        let img = rend.render(&splats, &cam, &l).unwrap();
        dump(&format!("ndotl_{name}"), &img);
        let (mut err, mut worst, mut count, mut dark, mut lit) = (0.0f64, 0.0f32, 0, 0, 0);
        for y in 0..SIZE {
            for x in 0..SIZE {
                let (d, o, dir) = ray(&cam, x, y);
                if d > 0.9 * R {
                    continue; // away from the limb, where discs are seen edge-on
                }
                let t = -o.dot(dir) - (R * R - d * d).sqrt();
                let n = (o + dir * t) / R;
                let expect = albedo * n.dot(key).max(0.0);
                let got = srgb_to_linear(img.pixel(x, y)[0] as f32 / 255.0);
                let e = (got - expect).abs();
                err += e as f64;
                worst = worst.max(e);
                count += 1;
                if expect < 0.05 {
                    dark += 1;
                }
                if expect > 0.7 {
                    lit += 1;
                }
            }
        }
        let mean = err / count as f64;
        eprintln!("{name}: n·l error mean {mean:.4}, worst {worst:.4} over {count} px");
        assert!(
            dark > 50 && lit > 50,
            "{name}: the scene must span dark and lit parts"
        );
        assert!(mean < 0.02, "{name}: mean |I − albedo·n·l| = {mean:.4}");
        assert!(worst < 0.12, "{name}: worst |I − albedo·n·l| = {worst:.4}");
    }
}

fn mean_abs_diff(a: &Image, b: &Image) -> (f64, f64) {
    let mut sum = 0u64;
    let mut big = 0usize;
    for (pa, pb) in a.rgba.chunks(4).zip(b.rgba.chunks(4)) {
        let d: u32 = (0..3)
            .map(|c| (pa[c] as i32 - pb[c] as i32).unsigned_abs())
            .sum();
        sum += d as u64;
        big += (d > 30) as usize;
    }
    let px = (a.width * a.height) as f64;
    (sum as f64 / (3.0 * px), big as f64 / px)
}

#[test]
fn cpu_splat_and_splat_agree() {
    let reg = registry();
    let Some(mut gpu) = renderer(&reg, "splat") else {
        return;
    };
    let mut cpu = renderer(&reg, "cpu_splat").unwrap();
    let splats = fibonacci_sphere(N, Vec3::ZERO, R, [0.2, 0.6, 0.9]);
    let cam = camera();
    let l = Lighting::default();
    let a = cpu.render(&splats, &cam, &l).unwrap();
    let b = gpu.render(&splats, &cam, &l).unwrap();
    let (mean, big) = mean_abs_diff(&a, &b);
    eprintln!(
        "cpu_splat vs splat: mean {mean:.3}/255, {:.3}% pixels differ > 30",
        big * 100.0
    );
    assert!(mean < 1.0, "mean difference {mean:.3} of 255");
    assert!(big < 0.01, "{:.2}% of pixels differ clearly", big * 100.0);
}
