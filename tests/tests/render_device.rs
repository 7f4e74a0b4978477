//! Drawing the wgpu solver's particles from its own buffers (`GpuSplatRenderer::render_device`)
//! against drawing the same particles read back to the host: the same picture for every GPU
//! renderer and every look the device draws, without copying a particle.

use spherode_core::pipeline::{parse_pipeline, ColorBy, RenderSettings, StageSpec};
use spherode_core::{Aabb, Frame, Image, Pipeline, Registry, Solver, Vec3};
use spherode_gpu::sph::{DeviceParticles, WgpuSolver};
use spherode_render::{DeviceLook, GpuParams, GpuSplatRenderer, GpuStyle};
use spherode_sph::{build_world, SphSetup};
use std::path::Path;

const SCENE: &str = spherode_tests::SMALL_DAM;

/// Fraction of pixels whose channels differ by more than two levels.
fn differing(a: &Image, b: &Image) -> f64 {
    let n = a
        .rgba
        .chunks_exact(4)
        .zip(b.rgba.chunks_exact(4))
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 2))
        .count();
    n as f64 / (a.width * a.height) as f64
}

fn drawn(img: &Image) -> f64 {
    let bg = &img.rgba[..4];
    let n = img.rgba.chunks_exact(4).filter(|p| *p != bg).count();
    n as f64 / (img.width * img.height) as f64
}

#[test]
fn the_device_draws_what_the_host_draws_from_the_same_particles() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("device render", adapter.as_deref()) {
        return;
    }
    let pipeline: Pipeline = parse_pipeline(SCENE, Path::new("device_render.ron")).unwrap();
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    let setup = SphSetup::resolve(&pipeline, &reg).unwrap();
    let mut world = build_world(&setup, &[]).unwrap();
    let mut solver = WgpuSolver::new(setup, &world).expect("wgpu solver");
    for _ in 0..200 {
        solver.step(&mut world).expect("step");
    }
    let device: DeviceParticles = solver.device_particles();
    assert_eq!(device.count as usize, world.particles.len());
    let before = world.particles.position.clone();
    solver.sync(&mut world).expect("sync");
    assert_ne!(
        before, world.particles.position,
        "the fluid moved on the device"
    );

    let bounds = Aabb::new(Vec3::ZERO, Vec3::new(0.3, 0.2, 0.04));
    let spacing = pipeline.scene.spacing;
    for style in [GpuStyle::Splat, GpuStyle::HqSplat, GpuStyle::SphereImpostor] {
        let mut r = GpuSplatRenderer::new(style, GpuParams::default()).expect("renderer");
        for (color_by, walls, range) in [
            (ColorBy::Phase, true, None),
            (ColorBy::Speed, false, None),
            (ColorBy::Pressure, false, Some([0.0, 500.0])),
            (ColorBy::Density, true, None),
        ] {
            let settings = RenderSettings {
                renderer: StageSpec::named(style.name()),
                width: 160,
                height: 96,
                color_by,
                color_range: range,
                show_boundary: walls,
                ..RenderSettings::default()
            };
            let camera = spherode_render::camera_for(&settings, &bounds);
            let look = DeviceLook::new(&settings, spacing, camera.eye).expect("a device look");
            let on_device = r
                .render_device(&device, &look, &camera, &settings.lighting)
                .expect("device render");
            let frame = Frame {
                index: 0,
                time: world.time,
                steps: world.step,
                particles: &world.particles,
                spacing,
            };
            let splats = spherode_render::splats_from_frame_facing(&frame, &settings, camera.eye);
            let on_host =
                spherode_core::Renderer::render(&mut r, &splats, &camera, &settings.lighting)
                    .expect("host render");
            let what = format!("{} by {} walls {walls}", style.name(), color_by.as_str());
            spherode_tests::render::dump(
                &format!("device_{}_{}", style.name(), color_by.as_str()),
                &on_device,
            );
            assert!(
                drawn(&on_device) > 0.02,
                "{what}: the device drew {:.3}",
                drawn(&on_device)
            );
            let d = differing(&on_device, &on_host);
            assert!(
                d < 0.005,
                "{what}: {:.4} of the pixels differ from the host's",
                d
            );
        }
    }
}

#[test]
fn looks_that_need_the_host_are_not_drawn_on_the_device() {
    let eye = Vec3::new(0.0, 0.0, 1.0);
    let base = RenderSettings::default();
    assert!(DeviceLook::new(&base, 0.01, eye).is_some());
    let eroded = RenderSettings {
        color_by: ColorBy::ErodedDepth,
        ..base.clone()
    };
    assert!(
        DeviceLook::new(&eroded, 0.01, eye).is_none(),
        "solid depths live on the host"
    );
    let surface = RenderSettings {
        surface_only: true,
        ..base
    };
    assert!(
        DeviceLook::new(&surface, 0.01, eye).is_none(),
        "colour-field normals live on the host"
    );
}
