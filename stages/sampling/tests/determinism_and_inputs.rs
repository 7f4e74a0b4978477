//! Same seed, same points on any thread count; bad OBJ files give errors naming file and line.

mod common;

use common::{bunny, request, temp_dir};
use spherode_core::pipeline::SolidSpec;
use spherode_core::registry::SamplerKind;
use spherode_core::{Registry, SampleRequest, Sampled, Sampler};
use spherode_sampling::shapes::mesh_volume;
use spherode_sampling::{load_obj, place_solid, register_builtin};
use std::path::Path;

fn on_threads(k: usize, f: impl FnOnce() -> Sampled + Send) -> Sampled {
    rayon::ThreadPoolBuilder::new()
        .num_threads(k)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn same_seed_same_points_on_one_and_two_threads() {
    let mesh = bunny();
    let mut reg = Registry::new();
    register_builtin(&mut reg);
    let jitter: ron::Value = ron::from_str("(jitter: 0.7)").unwrap();
    let cases: [(&str, ron::Value, SampleRequest); 4] = [
        ("alias", ron::Value::Unit, request(50_000, 8)),
        ("cdf", ron::Value::Unit, request(50_000, 8)),
        ("poisson_disk", ron::Value::Unit, request(5_000, 8)),
        (
            "volume",
            jitter,
            SampleRequest {
                spacing: Some(0.05),
                ..request(0, 8)
            },
        ),
    ];
    for (name, params, req) in cases {
        let sampler = reg.create::<SamplerKind>(name, &params).unwrap();
        let one = on_threads(1, || sampler.sample(&mesh, &req).unwrap());
        let two = on_threads(2, || sampler.sample(&mesh, &req).unwrap());
        assert_eq!(one, two, "{name} differs between 1 and 2 threads");
        let other = sampler
            .sample(
                &mesh,
                &SampleRequest {
                    seed: 9,
                    ..req.clone()
                },
            )
            .unwrap();
        assert_ne!(
            one.cloud.positions, other.cloud.positions,
            "{name} ignores the seed"
        );
    }
}

#[test]
fn registry_has_every_sampler_and_checks_params() {
    let mut reg = Registry::new();
    register_builtin(&mut reg);
    assert_eq!(
        reg.names::<SamplerKind>(),
        ["alias", "cdf", "poisson_disk", "seed_linear", "volume"]
    );
    let typo: ron::Value = ron::from_str("(oversampel: 3.0)").unwrap();
    assert!(reg.create::<SamplerKind>("poisson_disk", &typo).is_err());
    let bad: ron::Value = ron::from_str("(oversample: 0.5)").unwrap();
    let s = reg.create::<SamplerKind>("poisson_disk", &bad).unwrap();
    assert!(s.sample(&bunny(), &request(10, 1)).is_err());
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn every_bad_obj_gives_its_error() {
    let dir = temp_dir("bad");
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    let cases = [
        ("empty.obj", String::new(), "empty.obj", "empty"),
        (
            "comments.obj",
            "# nothing here\n\n".to_string(),
            "comments.obj",
            "empty",
        ),
        ("nofaces.obj", tri.to_string(), "nofaces.obj", "no faces"),
        (
            "range.obj",
            format!("{tri}f 1 2 3\nf 1 2 9\n"),
            "range.obj:5:",
            "vertex 9",
        ),
        (
            "neg.obj",
            format!("{tri}f -1 -2 -4\n"),
            "neg.obj:4:",
            "vertex -4",
        ),
        (
            "nan.obj",
            format!("{tri}v 0 NaN 1\nf 1 2 3\n"),
            "nan.obj:4:",
            "not finite",
        ),
        (
            "inf.obj",
            format!("v inf 0 0\n{tri}f 2 3 4\n"),
            "inf.obj:1:",
            "not finite",
        ),
        (
            "text.obj",
            format!("{tri}v 1 two 3\nf 1 2 3\n"),
            "text.obj:4:",
            "not a number",
        ),
        (
            "flat.obj",
            format!("{tri}v 2 0 0\nf 1 2 4\n"),
            "flat.obj",
            "zero area",
        ),
    ];
    for (name, text, location, message) in cases {
        let path = write(&dir, name, &text);
        let e = load_obj(&path).unwrap_err().to_string();
        assert!(e.contains(location) && e.contains(message), "{name}: {e}");
    }
    let e = load_obj(&dir.join("absent.obj")).unwrap_err().to_string();
    assert!(e.contains("absent.obj"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_mtl_is_tolerated_and_degenerates_are_counted() {
    let dir = temp_dir("good");
    let text = "mtllib nowhere.mtl\nusemtl skin\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n\
                f 1 2 3\nf 1 2 4\nf 1 1 3\n";
    let mesh = load_obj(&write(&dir, "m.obj", text)).unwrap();
    assert_eq!(mesh.triangles.len(), 1);
    assert_eq!(mesh.skipped_degenerate, 2);
    let s = spherode_sampling::SurfaceSampler {
        method: spherode_sampling::PickMethod::Alias,
    }
    .sample(&mesh, &request(100, 1))
    .unwrap();
    assert_eq!((s.report.skipped, s.report.triangles_used), (2, 1));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn place_solid_puts_the_bunny_where_the_spec_says() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/bunny.obj"
    ));
    let spec = SolidSpec {
        mesh: path.to_path_buf(),
        scale: 0.2,
        rotation: glam::Vec3::new(0.0, 90.0, 0.0),
        translation: glam::Vec3::new(0.5, 0.3, 0.5),
        ..SolidSpec::default()
    };
    let spacing = 0.01;
    let cloud = place_solid(&spec, spacing, 1).unwrap();
    let expect = mesh_volume(&bunny()) * 0.2f64.powi(3) / (spacing as f64).powi(3);
    assert!(
        (cloud.len() as f64 / expect - 1.0).abs() < 0.06,
        "{} vs {expect:.0}",
        cloud.len()
    );
    let b = cloud.bounds();
    assert!((b.center() - spec.translation).length() < 0.03, "{b:?}");
    let layered = place_solid(
        &SolidSpec {
            surface_layer: true,
            ..spec
        },
        spacing,
        1,
    )
    .unwrap();
    assert!(layered.len() > cloud.len());
    assert!(layered.has_normals());
}
