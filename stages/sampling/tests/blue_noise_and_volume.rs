//! `poisson_disk` spreads points; `volume` fills closed meshes and refuses open ones.

mod common;

use common::{bunny, request, spot};
use glam::Vec3;
use spherode_core::{Mesh, SampleRequest, Sampler};
use spherode_sampling::bvh::solid_angle;
use spherode_sampling::grid::min_distance;
use spherode_sampling::poisson::max_radius;
use spherode_sampling::shapes::{cube_mesh, mesh_area, mesh_volume, sphere_mesh};
use spherode_sampling::{
    PickMethod, PoissonDiskSampler, SurfaceSampler, VolumeSampler, VolumeSamplerParams,
};

fn volume_request(spacing: f32, seed: u64) -> SampleRequest {
    SampleRequest {
        spacing: Some(spacing),
        ..request(0, seed)
    }
}

/// The exact winding number, summed over every triangle (the reference for the fast one).
fn exact_winding(mesh: &Mesh, q: Vec3) -> f32 {
    let s: f32 = (0..mesh.triangles.len())
        .map(|t| solid_angle(&mesh.triangle(t), q))
        .sum();
    s / (4.0 * std::f32::consts::PI)
}

#[test]
fn poisson_disk_gives_exact_count_and_spreads_far_beyond_uniform() {
    let mesh = bunny();
    let n = 10_000;
    let s = PoissonDiskSampler::default()
        .sample(&mesh, &request(n, 2))
        .unwrap();
    assert_eq!(s.cloud.len(), n);
    let measured = min_distance(&s.cloud.positions, 0.001).unwrap();
    assert_eq!(s.report.min_distance, Some(measured));
    let uniform = SurfaceSampler {
        method: PickMethod::Alias,
    }
    .sample(&mesh, &request(n, 2))
    .unwrap();
    let uniform_min = min_distance(&uniform.cloud.positions, 0.001).unwrap();
    let r_max = max_radius(mesh_area(&mesh), n);
    assert!(
        measured > 0.4 * r_max,
        "min distance {measured} vs r_max {r_max}"
    );
    assert!(
        measured > 10.0 * uniform_min,
        "{measured} vs uniform {uniform_min}"
    );
    assert!(s.cloud.has_normals());
}

#[test]
fn cube_fills_with_one_point_per_cell() {
    let s = VolumeSampler::default()
        .sample(&cube_mesh(1.0), &volume_request(0.1, 1))
        .unwrap();
    assert_eq!(s.cloud.len(), 1000);
    assert!(s
        .cloud
        .positions
        .iter()
        .all(|p| p.abs().max_element() < 0.5));
    // Normals point to the nearest face.
    for (p, n) in s.cloud.positions.iter().zip(&s.cloud.normals) {
        let a = p.abs();
        let axis = a.max_position();
        let second = (0..3)
            .filter(|&k| k != axis)
            .map(|k| a[k])
            .fold(0.0f32, f32::max);
        if a[axis] - second > 1e-3 {
            assert!(n[axis].abs() > 0.7 && n[axis] * p[axis] > 0.0, "{p} {n}");
        }
    }
}

#[test]
fn sphere_count_matches_volume_over_spacing_cubed() {
    let mesh = sphere_mesh(1.0, 48, 96);
    let spacing = 0.05;
    let expect = mesh_volume(&mesh) / (spacing as f64).powi(3);
    for jitter in [0.0, 0.5] {
        let sampler = VolumeSampler {
            params: VolumeSamplerParams {
                jitter,
                ..Default::default()
            },
        };
        let s = sampler.sample(&mesh, &volume_request(spacing, 4)).unwrap();
        let n = s.cloud.len() as f64;
        assert!(
            (n / expect - 1.0).abs() < 0.02,
            "jitter {jitter}: {n} points, expected {expect:.0}"
        );
        for (p, normal) in s.cloud.positions.iter().zip(&s.cloud.normals) {
            assert!(p.length() < 1.0, "{p} is outside");
            if p.length() > 0.2 {
                assert!(normal.dot(p.normalize()) > 0.98, "{p} {normal}");
            }
        }
    }
}

#[test]
fn bunny_fills_inside_at_the_requested_spacing() {
    let mesh = bunny();
    let spacing = mesh.bounds().size().max_element() / 40.0;
    let s = VolumeSampler::default()
        .sample(&mesh, &volume_request(spacing, 1))
        .unwrap();
    let expect = mesh_volume(&mesh) / (spacing as f64).powi(3);
    let n = s.cloud.len() as f64;
    assert!(
        (n / expect - 1.0).abs() < 0.05,
        "{n} points, expected {expect:.0}"
    );
    // Every point checked against the exact winding number (a spread-out subset, for speed).
    for p in s.cloud.positions.iter().step_by(s.cloud.len() / 150) {
        assert!(exact_winding(&mesh, *p) > 0.5, "{p} is not inside");
    }
    assert!(s.cloud.has_normals());
}

#[test]
fn spot_fills_although_its_uv_seams_split_vertices() {
    let mesh = spot();
    let spacing = mesh.bounds().size().max_element() / 30.0;
    let s = VolumeSampler::default()
        .sample(&mesh, &volume_request(spacing, 1))
        .unwrap();
    let expect = mesh_volume(&mesh) / (spacing as f64).powi(3);
    assert!(
        (s.cloud.len() as f64 / expect - 1.0).abs() < 0.08,
        "{} vs {expect:.0}",
        s.cloud.len()
    );
}

#[test]
fn open_meshes_are_refused_with_a_clear_message() {
    let mut mesh = bunny();
    let cut = mesh.bounds().max.y - 0.3 * mesh.bounds().size().y;
    let positions = mesh.positions.clone();
    mesh.triangles
        .retain(|t| t.iter().all(|&i| positions[i as usize].y < cut));
    let e = VolumeSampler::default()
        .sample(&mesh, &volume_request(0.05, 1))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("not closed") && e.contains("open edges") && e.contains("bunny.obj"),
        "{e}"
    );
    let e = VolumeSampler::default()
        .sample(&cube_mesh(1.0), &request(0, 1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("spacing"), "{e}");
}
