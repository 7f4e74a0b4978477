//! The bunny written as binary and ASCII STL and as binary and ASCII PLY loads to the same
//! geometry as the OBJ and samples to the same points; broken files give errors naming them.
//!
//! The writers here are written by hand, apart from the loaders, so a loader that misreads a
//! format cannot agree with a writer that makes the same mistake.

mod common;

use common::{bunny, temp_dir};
use spherode_core::pipeline::SolidSpec;
use spherode_core::{Mesh, NormalSource, SampleRequest};
use spherode_sampling::shapes::{mesh_area, mesh_volume};
use spherode_sampling::{load_mesh, load_obj, place_solid, PickMethod, SurfaceSampler};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn corners(mesh: &Mesh, t: usize) -> impl Iterator<Item = f32> + '_ {
    mesh.triangle(t).into_iter().flat_map(|v| v.to_array())
}

/// Binary STL whose header starts with `solid`, as many exporters write it.
fn binary_stl(mesh: &Mesh) -> Vec<u8> {
    let mut out = vec![b' '; 80];
    out[..24].copy_from_slice(b"solid bunny (binary STL)");
    out.extend((mesh.triangles.len() as u32).to_le_bytes());
    for t in 0..mesh.triangles.len() {
        let n = mesh.face_normal(t).to_array().into_iter();
        for f in n.chain(corners(mesh, t)) {
            out.extend(f.to_le_bytes());
        }
        out.extend([0, 0]);
    }
    out
}

fn ascii_stl(mesh: &Mesh) -> Vec<u8> {
    let mut s = String::from("solid bunny\n");
    for t in 0..mesh.triangles.len() {
        let n = mesh.face_normal(t);
        writeln!(s, "  facet normal {} {} {}\n    outer loop", n.x, n.y, n.z).unwrap();
        for v in mesh.triangle(t) {
            writeln!(s, "      vertex {} {} {}", v.x, v.y, v.z).unwrap();
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid bunny\n");
    s.into_bytes()
}

fn ply(mesh: &Mesh, ascii: bool) -> Vec<u8> {
    let format = if ascii {
        "ascii"
    } else {
        "binary_little_endian"
    };
    let mut out = format!(
        "ply\nformat {format} 1.0\ncomment the bunny\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nelement face {}\n\
         property list uchar uint vertex_indices\nend_header\n",
        mesh.positions.len(),
        mesh.triangles.len()
    )
    .into_bytes();
    for p in &mesh.positions {
        match ascii {
            true => out.extend(format!("{} {} {}\n", p.x, p.y, p.z).into_bytes()),
            false => p
                .to_array()
                .iter()
                .for_each(|f| out.extend(f.to_le_bytes())),
        }
    }
    for &[a, b, c] in &mesh.triangles {
        match ascii {
            true => out.extend(format!("3 {a} {b} {c}\n").into_bytes()),
            false => {
                out.push(3);
                [a, b, c].iter().for_each(|i| out.extend(i.to_le_bytes()));
            }
        }
    }
    out
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Per-triangle sample counts, and the points, for one seed.
fn samples(mesh: &Mesh) -> (Vec<u32>, Vec<glam::Vec3>) {
    let request = SampleRequest {
        count: 20_000,
        spacing: None,
        seed: 11,
        normals: NormalSource::Face,
    };
    let sampler = SurfaceSampler {
        method: PickMethod::Alias,
    };
    let (sampled, tris) = sampler.sample_with_triangles(mesh, &request).unwrap();
    let mut counts = vec![0u32; mesh.triangles.len()];
    tris.iter().for_each(|&t| counts[t as usize] += 1);
    (counts, sampled.cloud.positions)
}

#[test]
fn stl_and_ply_bunnies_sample_like_the_obj() {
    let dir = temp_dir("formats");
    let obj = bunny();
    let files = [
        write(&dir, "bunny_binary.stl", &binary_stl(&obj)),
        write(&dir, "bunny_ascii.stl", &ascii_stl(&obj)),
        write(&dir, "bunny_binary.ply", &ply(&obj, false)),
        write(&dir, "bunny_ascii.ply", &ply(&obj, true)),
        // Content decides when the extension says nothing.
        write(&dir, "bunny_stl_without_extension", &binary_stl(&obj)),
    ];
    let (obj_counts, obj_points) = samples(&obj);
    assert!(obj_counts.iter().filter(|&&c| c > 0).count() > 1000);
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy();
        let mesh = load_mesh(path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(mesh.triangles.len(), obj.triangles.len(), "{name}");
        assert_eq!(mesh.source.as_deref(), Some(path.as_path()), "{name}");
        let (area, obj_area) = (mesh_area(&mesh), mesh_area(&obj));
        assert!(
            (area - obj_area).abs() < 1e-9 * obj_area,
            "{name}: {area} vs {obj_area}"
        );
        let (vol, obj_vol) = (mesh_volume(&mesh), mesh_volume(&obj));
        assert!(
            (vol - obj_vol).abs() < 1e-9 * obj_vol,
            "{name}: {vol} vs {obj_vol}"
        );
        assert_eq!(mesh.bounds(), obj.bounds(), "{name}");
        let (counts, points) = samples(&mesh);
        assert!(counts == obj_counts, "{name}: per-triangle counts differ");
        assert!(points == obj_points, "{name}: sample points differ");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_solid_from_stl_is_the_solid_from_obj() {
    let dir = temp_dir("solid_stl");
    let stl = write(&dir, "bunny.stl", &binary_stl(&bunny()));
    let spec = |mesh: PathBuf| SolidSpec {
        mesh,
        scale: 0.2,
        ..SolidSpec::default()
    };
    let obj_path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/bunny.obj"
    ));
    let from_obj = place_solid(&spec(obj_path.to_path_buf()), 0.01, 3).unwrap();
    let from_stl = place_solid(&spec(stl), 0.01, 3).unwrap();
    assert!(from_obj.len() > 500, "{}", from_obj.len());
    assert_eq!(from_stl.positions, from_obj.positions);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn broken_and_unsupported_files_are_refused_naming_the_file() {
    let dir = temp_dir("broken_formats");
    let mesh = bunny();
    let full = binary_stl(&mesh);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "cut.stl",
            full[..84 + 50 * 10 + 7].to_vec(),
            "truncated binary STL",
        ),
        ("header_only.stl", full[..40].to_vec(), "84-byte header"),
        (
            "cloud.ply",
            b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n\
              property float z\nend_header\n0 0 0\n1 1 1\n"
                .to_vec(),
            "no face element",
        ),
        ("cut.ply", ply(&mesh, false)[..2000].to_vec(), "PLY"),
        (
            "model.off",
            b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".to_vec(),
            "'.off'",
        ),
        (
            "bad_ascii.stl",
            b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n".to_vec(),
            "STL",
        ),
    ];
    for (name, bytes, message) in cases {
        let path = write(&dir, name, &bytes);
        let e = load_mesh(&path).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(message), "{name}: {e}");
    }
    let e = load_mesh(&dir.join("model.off")).unwrap_err().to_string();
    assert!(
        e.contains("OBJ (.obj), STL (.stl"),
        "lists the supported formats: {e}"
    );
    // The old name loads every format too, so callers of it need no change.
    let stl = write(&dir, "b.stl", &full);
    assert_eq!(
        load_obj(&stl).unwrap().triangles.len(),
        mesh.triangles.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
