//! The surface of a ball of particles (a cubic lattice cut by a sphere) is a closed mesh with
//! the sphere's area and volume, outward normals, and it reads back from OBJ and PLY.

use glam::Vec3;
use spherode_core::pipeline::SurfaceFormat;
use spherode_core::registry::StageKind;
use spherode_core::{Mesh, Registry};
use spherode_surface::{SurfaceKind, SurfaceReconstructor};
use std::collections::HashMap;

/// Lattice points `spacing` apart within `radius` of `center`.
fn ball(center: Vec3, radius: f32, spacing: f32) -> Vec<Vec3> {
    let n = (radius / spacing).ceil() as i32 + 1;
    let mut out = Vec::new();
    for i in -n..=n {
        for j in -n..=n {
            for k in -n..=n {
                // Cell centres, so the lattice is symmetric about the centre.
                let p = Vec3::new(i as f32 + 0.5, j as f32 + 0.5, k as f32 + 0.5) * spacing;
                if p.length() <= radius {
                    out.push(center + p);
                }
            }
        }
    }
    out
}

/// Edges used by other than exactly two triangles (0 for a closed mesh).
fn open_edges(mesh: &Mesh) -> usize {
    let mut uses: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &mesh.triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *uses.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    uses.values().filter(|&&n| n != 2).count()
}

fn reconstructor(params: &str) -> Box<dyn SurfaceReconstructor> {
    let mut reg = Registry::new();
    spherode_surface::register_builtin(&mut reg);
    let params: ron::Value = ron::from_str(params).unwrap();
    reg.create::<SurfaceKind>("splashsurf", &params).unwrap()
}

const CENTER: Vec3 = Vec3::new(0.3, -0.2, 1.0);

/// What reconstructing a ball of radius 10 spacings with `params` gives.
struct Measured {
    particles: usize,
    mesh: Mesh,
    seconds: f64,
    /// Relative errors against the sphere's 4πR² and 4/3πR³.
    area_error: f64,
    volume_error: f64,
}

fn measure(params: &str) -> Measured {
    let (radius, spacing) = (0.1f32, 0.01f32);
    let points = ball(CENTER, radius, spacing);
    let t0 = std::time::Instant::now();
    let mesh = reconstructor(params).reconstruct(&points, spacing).unwrap();
    let seconds = t0.elapsed().as_secs_f64();
    let (pi, r) = (std::f64::consts::PI, radius as f64);
    Measured {
        particles: points.len(),
        area_error: mesh.surface_area() / (4.0 * pi * r * r) - 1.0,
        volume_error: mesh.signed_volume() / (4.0 / 3.0 * pi * r * r * r) - 1.0,
        mesh,
        seconds,
    }
}

fn report(params: &str, m: &Measured) {
    println!(
        "{params:50} {:>5} particles → {:>6} vertices, {:>6} triangles in {:.3} s; open edges {}, area {:+.2} %, volume {:+.2} %",
        m.particles,
        m.mesh.positions.len(),
        m.mesh.triangles.len(),
        m.seconds,
        open_edges(&m.mesh),
        100.0 * m.area_error,
        100.0 * m.volume_error,
    );
}

fn check_sphere(params: &str) -> Mesh {
    let m = measure(params);
    report(params, &m);
    let mesh = m.mesh;
    assert!(!mesh.triangles.is_empty());
    assert_eq!(open_edges(&mesh), 0, "the mesh is not closed");
    assert!(m.area_error.abs() < 0.05, "area off by {}", m.area_error);
    assert!(
        m.volume_error.abs() < 0.05,
        "volume off by {} (near -2: the triangles wind inward)",
        m.volume_error
    );
    // Every vertex normal points away from the centre, and has unit length.
    let normals = mesh.normals.as_ref().expect("vertex normals");
    assert_eq!(normals.len(), mesh.positions.len());
    for (p, n) in mesh.positions.iter().zip(normals) {
        assert!((n.length() - 1.0).abs() < 1e-3, "normal {n} is not unit");
        assert!(n.dot((*p - CENTER).normalize()) > 0.8, "normal {n} at {p}");
    }
    mesh
}

#[test]
fn default_surface_of_a_ball_is_closed_with_its_area_and_volume() {
    check_sphere("()");
}

#[test]
fn raw_marching_cubes_surface_is_closed_too() {
    check_sphere("(decimate: false, smoothing_iterations: 0, normal_smoothing_iterations: 0)");
}

#[test]
fn coarser_cubes_and_more_smoothing_stay_within_tolerance() {
    check_sphere("(cube_size: 1.0, smoothing_iterations: 30)");
}

#[test]
fn no_particles_give_an_empty_mesh_and_bad_params_are_refused() {
    let mesh = reconstructor("()").reconstruct(&[], 0.01).unwrap();
    assert!(mesh.triangles.is_empty() && mesh.positions.is_empty());
    let mut reg = Registry::new();
    spherode_surface::register_builtin(&mut reg);
    for bad in ["(cube_size: 0.0)", "(iso_value: -1.0)", "(cube: 1.0)"] {
        let params: ron::Value = ron::from_str(bad).unwrap();
        let err = reg
            .create::<SurfaceKind>("splashsurf", &params)
            .err()
            .unwrap_or_else(|| panic!("{bad} accepted"))
            .to_string();
        assert!(
            err.contains(SurfaceKind::KIND) && err.contains("splashsurf"),
            "{err}"
        );
    }
    assert!(reconstructor("()").reconstruct(&[Vec3::ZERO], 0.0).is_err());
}

#[test]
fn meshes_read_back_from_obj_and_ply() {
    let mesh = check_sphere("()");
    let dir = std::env::temp_dir().join(format!("spherode-surface-{}", std::process::id()));
    for format in [SurfaceFormat::Obj, SurfaceFormat::Ply] {
        let path = dir.join(format!("ball.{}", format.extension()));
        spherode_surface::write_mesh(&path, &mesh, format).unwrap();
        let back = spherode_sampling::load_mesh(&path).unwrap();
        assert_eq!(back.triangles.len(), mesh.triangles.len(), "{format}");
        let (a, b) = (back.surface_area(), mesh.surface_area());
        assert!((a / b - 1.0).abs() < 1e-4, "{format}: area {a} vs {b}");
        assert!(!path
            .with_extension(format!("{}.tmp", format.extension()))
            .exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The figures behind the defaults: `cargo test -p spherode-surface --test sphere -- --ignored --nocapture`.
#[test]
#[ignore]
fn survey() {
    for params in [
        "()",
        "(smoothing_iterations: 0)",
        "(smoothing_iterations: 30)",
        "(decimate: false, smoothing_iterations: 0)",
        "(cube_size: 0.25)",
        "(cube_size: 0.75)",
        "(cube_size: 1.0)",
        "(iso_value: 0.5)",
        "(smoothing_length: 1.5)",
    ] {
        report(params, &measure(params));
    }
}
