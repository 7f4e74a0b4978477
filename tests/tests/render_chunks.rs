//! Clouds larger than one upload are drawn in chunks with the same result as in one go.

use glam::Vec3;
use spherode_core::registry::RendererKind;
use spherode_core::{Error, Lighting};
use spherode_render::scenes::{fibonacci_sphere, front_camera};
use spherode_tests::gpu_available_or_skip;
use spherode_tests::render::dump;

#[test]
fn chunked_gpu_rendering_matches_single_upload() {
    let reg = spherode_tests::render::registry();
    let splats = fibonacci_sphere(5000, Vec3::ZERO, 1.0, [0.7, 0.7, 0.2]);
    let cam = front_camera(4.0, 1.0, 40.0, 96, 96);
    let l = Lighting::default();
    for name in ["splat", "hq_splat", "sphere_impostor"] {
        let chunked: ron::Value = ron::from_str("(chunk_splats: 1234)").unwrap();
        let mut small = match reg.create::<RendererKind>(name, &chunked) {
            Ok(r) => r,
            Err(Error::Gpu(m)) => {
                gpu_available_or_skip(name, Some(&m));
                return;
            }
            Err(e) => panic!("{name}: {e}"),
        };
        let mut whole = reg.create::<RendererKind>(name, &ron::Value::Unit).unwrap();
        let a = small.render(&splats, &cam, &l).unwrap();
        let b = whole.render(&splats, &cam, &l).unwrap();
        dump(&format!("chunked_{name}"), &a);
        let differing = a
            .rgba
            .chunks(4)
            .zip(b.rgba.chunks(4))
            .filter(|(p, q)| (0..3).any(|c| (p[c] as i32 - q[c] as i32).abs() > 2));
        assert_eq!(differing.count(), 0, "{name}: chunked image differs");
    }
}

#[test]
fn bad_gpu_params_are_refused() {
    let reg = spherode_tests::render::registry();
    let typo: ron::Value = ron::from_str("(chunk_splat: 10)").unwrap();
    match reg.create::<RendererKind>("splat", &typo) {
        Err(Error::StageParams { message, .. }) => {
            assert!(message.contains("chunk_splat"), "{message}")
        }
        Err(e) => panic!("expected a params error, got {e}"),
        Ok(_) => panic!("a misspelt key must be refused"),
    }
}
