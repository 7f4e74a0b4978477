//! Surface samples lie on the mesh, follow the areas, are uniform inside a triangle and carry
//! the right normals.

mod common;

use common::{bunny, request};
use glam::Vec3;
use spherode_core::{Mesh, NormalSource, SampleRequest, Sampler};
use spherode_sampling::bvh::TriangleBvh;
use spherode_sampling::shapes::sphere_mesh;
use spherode_sampling::{PickMethod, PoissonDiskSampler, SurfaceSampler};

const METHODS: [PickMethod; 3] = [PickMethod::SeedLinear, PickMethod::Cdf, PickMethod::Alias];

fn bvh(mesh: &Mesh) -> TriangleBvh {
    let tris: Vec<[Vec3; 3]> = (0..mesh.triangles.len())
        .map(|t| mesh.triangle(t))
        .collect();
    TriangleBvh::new(&tris)
}

#[test]
fn every_sample_lies_on_the_bunny() {
    let mesh = bunny();
    let tree = bvh(&mesh);
    let tol = 1e-5 * mesh.bounds().size().length();
    for method in METHODS {
        let s = SurfaceSampler { method }
            .sample(&mesh, &request(2000, 3))
            .unwrap();
        assert_eq!(s.cloud.len(), 2000);
        for p in &s.cloud.positions {
            let d = tree.nearest(*p).unwrap().distance;
            assert!(
                d < tol,
                "{}: point {p} is {d} off the surface",
                method.name()
            );
        }
    }
    let s = PoissonDiskSampler::default()
        .sample(&mesh, &request(2000, 3))
        .unwrap();
    assert!(s
        .cloud
        .positions
        .iter()
        .all(|p| tree.nearest(*p).unwrap().distance < tol));
}

/// χ² of per-triangle counts against the area proportions, at a fixed seed.
#[test]
fn per_triangle_counts_pass_chi_square() {
    // A UV sphere: triangle areas vary by a factor of ~20 from pole to equator.
    let mesh = sphere_mesh(1.0, 16, 32);
    let n = 200_000;
    let areas: Vec<f64> = (0..mesh.triangles.len())
        .map(|t| mesh.area(t) as f64)
        .collect();
    let total: f64 = areas.iter().sum();
    let dof = (areas.len() - 1) as f64;
    // The 99.99th percentile of χ²(dof) is below dof + 4.9·√(2 dof) for dof in the hundreds.
    let limit = dof + 4.9 * (2.0 * dof).sqrt();
    for method in METHODS {
        let (_, ids) = SurfaceSampler { method }
            .sample_with_triangles(&mesh, &request(n, 11))
            .unwrap();
        let mut counts = vec![0f64; areas.len()];
        for t in ids {
            counts[t as usize] += 1.0;
        }
        let chi2: f64 = counts
            .iter()
            .zip(&areas)
            .map(|(o, a)| {
                let e = n as f64 * a / total;
                (o - e) * (o - e) / e
            })
            .sum();
        assert!(
            chi2 < limit,
            "{}: chi2 {chi2:.1} over {limit:.1} (dof {dof})",
            method.name()
        );
        // The same test must be able to fail: counts as if every triangle were equally likely.
        let flat: f64 = areas
            .iter()
            .map(|a| {
                let (o, e) = (n as f64 / areas.len() as f64, n as f64 * a / total);
                (o - e) * (o - e) / e
            })
            .sum();
        assert!(flat > 10.0 * limit);
    }
}

#[test]
fn points_are_uniform_inside_a_triangle() {
    let (a, b, c) = (
        Vec3::ZERO,
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(0.5, 2.0, 0.0),
    );
    let mesh = Mesh {
        positions: vec![a, b, c],
        triangles: vec![[0, 1, 2]],
        ..Mesh::default()
    };
    let n = 160_000;
    let s = SurfaceSampler {
        method: PickMethod::Alias,
    }
    .sample(&mesh, &request(n, 5))
    .unwrap();
    let (e1, e2) = (b - a, c - a);
    // Bin by the 16 congruent sub-triangles of a 4-fold subdivision: equal areas, equal counts.
    let mut up = [[0f64; 4]; 4];
    let mut down = [[0f64; 4]; 4];
    let mut mean = Vec3::ZERO;
    for &p in &s.cloud.positions {
        mean += p;
        // Solve p = a + v e1 + w e2 in the plane z = 0.
        let q = p - a;
        let d = e1.x * e2.y - e1.y * e2.x;
        let v = (q.x * e2.y - q.y * e2.x) / d;
        let w = (e1.x * q.y - e1.y * q.x) / d;
        assert!(v >= -1e-5 && w >= -1e-5 && v + w <= 1.0 + 1e-5);
        let (x, y) = ((4.0 * v).clamp(0.0, 3.9999), (4.0 * w).clamp(0.0, 3.9999));
        let (i, j) = (x as usize, y as usize);
        if x.fract() + y.fract() < 1.0 || i + j >= 3 {
            up[i.min(3 - j.min(3))][j] += 1.0;
        } else {
            down[i][j] += 1.0;
        }
    }
    let mut bins = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            if i + j <= 3 {
                bins.push(up[i][j]);
            }
            if i + j <= 2 {
                bins.push(down[i][j]);
            }
        }
    }
    assert_eq!(bins.len(), 16);
    let e = n as f64 / 16.0;
    let chi2: f64 = bins.iter().map(|o| (o - e) * (o - e) / e).sum();
    // χ²(15) 99.99th percentile ≈ 44.3.
    assert!(chi2 < 44.3, "chi2 {chi2:.1}, bins {bins:?}");
    let centroid = (a + b + c) / 3.0;
    assert!((mean / n as f32 - centroid).length() < 0.01);
}

#[test]
fn normals_agree_with_the_face() {
    let mesh = bunny();
    let face = request(20_000, 9);
    let (s, ids) = SurfaceSampler {
        method: PickMethod::Alias,
    }
    .sample_with_triangles(&mesh, &face)
    .unwrap();
    for (n, &t) in s.cloud.normals.iter().zip(&ids) {
        assert!((*n - mesh.face_normal(t as usize)).length() < 1e-6);
    }
    let vertex = SampleRequest {
        normals: NormalSource::Vertex,
        ..face
    };
    let (s, ids) = SurfaceSampler {
        method: PickMethod::Alias,
    }
    .sample_with_triangles(&mesh, &vertex)
    .unwrap();
    let agree = s
        .cloud
        .normals
        .iter()
        .zip(&ids)
        .filter(|(n, &t)| {
            (n.length() - 1.0).abs() < 1e-4 && n.dot(mesh.face_normal(t as usize)) > 0.0
        })
        .count();
    assert!(
        agree as f64 > 0.999 * ids.len() as f64,
        "{agree} of {}",
        ids.len()
    );
    // Interpolated, not flat: most differ from the face normal.
    let differ = s
        .cloud
        .normals
        .iter()
        .zip(&ids)
        .filter(|(n, &t)| n.dot(mesh.face_normal(t as usize)) < 0.99999)
        .count();
    assert!(differ > ids.len() / 2);
}

#[test]
fn colors_come_from_vertex_colors() {
    let mesh = Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        triangles: vec![[0, 1, 2]],
        colors: Some(vec![[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
        ..Mesh::default()
    };
    let s = SurfaceSampler {
        method: PickMethod::Cdf,
    }
    .sample(&mesh, &request(100, 1))
    .unwrap();
    assert!(s.cloud.colors.unwrap().iter().all(|c| *c == [255, 0, 0]));
}
