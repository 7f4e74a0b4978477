//! `spherode surface` and `export.surface` end to end: a cloud becomes one closed mesh, a run
//! folder a mesh per snapshot, and a run with `export.surface` writes them as it goes.

mod common;

use common::{fresh_dir, refused, root, solid_pipeline, spherode_in};
use std::collections::HashMap;
use std::path::Path;

fn dir(name: &str) -> std::path::PathBuf {
    fresh_dir("surface", name)
}

fn ok(o: &std::process::Output) -> String {
    assert!(
        o.status.success(),
        "spherode failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Triangles of an OBJ file (1-based `f a//a b//b c//c` or `f a b c`), as 0-based indices.
fn obj_triangles(path: &Path) -> (usize, Vec<[u32; 3]>) {
    let text = std::fs::read_to_string(path).unwrap();
    let vertices = text.lines().filter(|l| l.starts_with("v ")).count();
    let normals = text.lines().filter(|l| l.starts_with("vn ")).count();
    assert_eq!(
        vertices,
        normals,
        "{}: one normal per vertex",
        path.display()
    );
    let tris = text
        .lines()
        .filter_map(|l| l.strip_prefix("f "))
        .map(|f| {
            let idx: Vec<u32> = f
                .split_whitespace()
                .map(|c| c.split('/').next().unwrap().parse::<u32>().unwrap() - 1)
                .collect();
            [idx[0], idx[1], idx[2]]
        })
        .collect();
    (vertices, tris)
}

/// True when every edge is shared by exactly two triangles.
fn closed(tris: &[[u32; 3]]) -> bool {
    let mut uses: HashMap<(u32, u32), u32> = HashMap::new();
    for t in tris {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *uses.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    uses.values().all(|&n| n == 2)
}

#[test]
fn a_sampled_cloud_becomes_one_closed_mesh() {
    let d = dir("cloud");
    let cloud = d.join("bunny.ply");
    let bunny = root().join("assets/bunny.obj");
    let sample = [
        "sample",
        bunny.to_str().unwrap(),
        "--sampler",
        "volume",
        "--spacing",
        "0.05",
        "-o",
        cloud.to_str().unwrap(),
    ];
    ok(&spherode_in(&d, &sample));
    // No pipeline beside it: the spacing is estimated from the points.
    let o = spherode_in(&d, &["surface", "bunny.ply", "--json"]);
    let v: serde_json::Value = serde_json::from_str(ok(&o).trim()).unwrap();
    let spacing = v["spacing"].as_f64().unwrap();
    assert!(
        (spacing - 0.05).abs() < 0.005,
        "estimated spacing {spacing}"
    );
    assert_eq!(v["meshes"], 1);
    assert!(v["particles"].as_u64().unwrap() > 1000, "{v}");
    let mesh = d.join("bunny.obj");
    assert_eq!(
        Path::new(v["output"].as_str().unwrap()),
        Path::new("bunny.obj")
    );
    let (vertices, tris) = obj_triangles(&mesh);
    assert_eq!(v["triangles"].as_u64().unwrap() as usize, tris.len());
    assert_eq!(v["vertices"].as_u64().unwrap() as usize, vertices);
    assert!(
        tris.len() > 500 && closed(&tris),
        "{} triangles",
        tris.len()
    );

    // PLY by -o's extension, params from the command line; the text line names the file.
    let o = spherode_in(
        &d,
        &[
            "surface",
            "bunny.ply",
            "-o",
            "fine.ply",
            "--spacing",
            "0.05",
            "--params",
            "(cube_size: 0.25, decimate: false)",
        ],
    );
    let line = ok(&o);
    assert!(
        line.contains("fine.ply") && line.contains("triangles"),
        "{line}"
    );
    let bytes = std::fs::read(d.join("fine.ply")).unwrap();
    assert!(bytes.starts_with(b"ply\nformat binary_little_endian 1.0\n"));
    let faces = spherode_sampling::load_mesh(&d.join("fine.ply")).unwrap();
    assert!(
        faces.triangles.len() > 2 * tris.len(),
        "finer cubes, more triangles"
    );

    // Refusals: an unknown extension, the input itself, bad params, a bad spacing.
    for (args, says) in [
        (vec!["surface", "bunny.ply", "-o", "x.stl"], ".obj or .ply"),
        (vec!["surface", "bunny.ply", "-o", "bunny.ply"], "input"),
        (
            vec!["surface", "bunny.ply", "--params", "(cube: 1)"],
            "cube",
        ),
        (vec!["surface", "bunny.ply", "--spacing", "0"], "--spacing"),
        (vec!["surface", "missing.ply"], "missing.ply"),
    ] {
        let err = refused(&spherode_in(&d, &args));
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_run_exports_surfaces_and_the_command_remeshes_its_snapshots() {
    let d = dir("run");
    let spot = root().join("assets/spot.obj");
    let pipeline = d.join("p.ron");
    let text = solid_pipeline(spot.to_str().unwrap()).replace(
        "\n)",
        "\n    run: (duration: 0.02, fps: 100.0),\n    export: (surface: ()),\n)",
    );
    std::fs::write(&pipeline, text).unwrap();
    let out = d.join("out");
    let run = [
        "-q",
        "run",
        pipeline.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ];
    let v: serde_json::Value = serde_json::from_str(ok(&spherode_in(&d, &run)).trim()).unwrap();
    let frames = v["frames"].as_u64().unwrap() as usize;
    assert!(frames >= 2, "{v}");
    assert_eq!(
        v["surface"]["meshes"].as_u64().unwrap() as usize,
        2 * frames,
        "{v}"
    );
    for k in 0..frames {
        for name in [format!("frame_{k:05}.obj"), format!("solid_{k:05}.obj")] {
            let (_, tris) = obj_triangles(&out.join("surface").join(&name));
            assert!(!tris.is_empty() && closed(&tris), "{name}");
        }
    }

    // The command on the run folder: the run's spacing, one solid mesh per snapshot.
    let remesh = out.join("again");
    let o = spherode_in(
        &d,
        &[
            "surface",
            out.to_str().unwrap(),
            "--phase",
            "solid",
            "--format",
            "ply",
            "-o",
            remesh.to_str().unwrap(),
            "--json",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(ok(&o).trim()).unwrap();
    assert_eq!(v["frames"].as_u64().unwrap() as usize, frames);
    assert_eq!(v["meshes"].as_u64().unwrap() as usize, frames);
    assert_eq!(v["spacing"].as_f64().unwrap(), 0.01);
    assert_eq!(v["phase"], "solid");
    for k in 0..frames {
        let mesh = spherode_sampling::load_mesh(&remesh.join(format!("solid_{k:05}.ply"))).unwrap();
        assert!(!mesh.triangles.is_empty());
    }
    // A folder without snapshots says so.
    let err = refused(&spherode_in(&d, &["surface", d.to_str().unwrap()]));
    assert!(err.contains("no particle snapshots"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
