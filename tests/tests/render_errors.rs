//! Wrong inputs give clear errors from every renderer, and a missing GPU falls back.

use glam::Vec3;
use spherode_core::pipeline::StageSpec;
use spherode_core::{Camera, Lighting, SplatCloud};
use spherode_render::renderer_with_fallback;
use spherode_render::scenes::{fibonacci_sphere, front_camera};
use spherode_tests::render::{registry, renderer, ALL};

#[test]
fn empty_nan_and_zero_size_are_refused() {
    let reg = registry();
    let good = fibonacci_sphere(100, Vec3::ZERO, 1.0, [1.0; 3]);
    let cam = front_camera(4.0, 1.0, 40.0, 32, 32);
    let l = Lighting::default();
    for name in ALL {
        let Some(mut r) = renderer(&reg, name) else {
            continue;
        };
        let e = r
            .render(&SplatCloud::default(), &cam, &l)
            .unwrap_err()
            .to_string();
        assert!(e.contains(name) && e.contains("empty"), "{name}: {e}");

        let mut nan = good.clone();
        nan.positions[7] = Vec3::new(f32::NAN, 0.0, 0.0);
        let e = r.render(&nan, &cam, &l).unwrap_err().to_string();
        assert!(
            e.contains("splat 7") && e.contains("non-finite"),
            "{name}: {e}"
        );

        let zero = Camera { width: 0, ..cam };
        let e = r.render(&good, &zero, &l).unwrap_err().to_string();
        assert!(e.contains("0x32") && e.contains("no pixels"), "{name}: {e}");

        let mut short = good.clone();
        short.radii.pop();
        assert!(r
            .render(&short, &cam, &l)
            .unwrap_err()
            .to_string()
            .contains("differ in length"));

        // Still renders afterwards.
        assert_eq!(r.render(&good, &cam, &l).unwrap().rgba.len(), 32 * 32 * 4);
    }
}

#[test]
fn fallback_gives_a_working_renderer() {
    let reg = registry();
    let (mut r, warning) = renderer_with_fallback(&reg, &StageSpec::named("hq_splat")).unwrap();
    if let Some(w) = &warning {
        assert_eq!(r.name(), "cpu_splat");
        assert!(w.contains("mesa-vulkan-drivers"), "{w}");
    } else {
        assert_eq!(r.name(), "hq_splat");
    }
    let img = r
        .render(
            &fibonacci_sphere(200, Vec3::ZERO, 1.0, [1.0; 3]),
            &front_camera(4.0, 1.0, 40.0, 16, 16),
            &Lighting::default(),
        )
        .unwrap();
    assert_eq!((img.width, img.height), (16, 16));
    let unknown = renderer_with_fallback(&reg, &StageSpec::named("splatt"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        unknown.contains("known: cpu_splat, hq_splat, sphere_impostor, splat"),
        "{unknown}"
    );
}
