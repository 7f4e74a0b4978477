//! What SPH users take to Blender and ParaView, through the CLI: particle ids that follow
//! their particles across the solver's memory reorders, a `.pvd` series with every frame's
//! time, STL and PLY meshes sampled like the OBJ they came from, and a pipeline run from
//! another folder.

mod common;

use common::{fresh_dir, root, spherode_in};
use std::path::Path;

/// A small dam break with a memory reorder every 5 steps and PLY and VTK snapshots.
const SCENE: &str = r#"(
    name: "interchange",
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.2, 0.12, 0.03)),
        spacing: 0.006,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.06, 0.09, 0.03))],
    ),
    sph: (reorder_every: 5),
    run: (duration: 0.03, fps: 200.0),
    export: (ply: true, vtk: true, skip_boundary: true),
)"#;

fn ok(o: &std::process::Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn ids_follow_particles_across_reorders_and_the_pvd_lists_every_frame() {
    let dir = fresh_dir("interchange", "ids");
    std::fs::write(dir.join("scene.ron"), SCENE).unwrap();
    ok(&spherode_in(
        &dir,
        &["run", "scene.ron", "--out", "run", "-q"],
    ));
    let frames: Vec<_> = {
        let mut v: Vec<_> = std::fs::read_dir(dir.join("run/particles"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        v.sort();
        v
    };
    assert!(frames.len() >= 5, "{} frames", frames.len());
    // Each frame holds every fluid particle once; the particle with a given id moves by no
    // more than its speed allows between two frames, although the arrays were reordered.
    let read = |p: &Path| spherode_export::read_particles_ply(p).unwrap();
    let first = read(&frames[0]);
    let n = first.len();
    let mut ids: Vec<u32> = first.id.clone();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), n, "ids are unique");
    let (mut prev, dt) = (first, 1.0 / 200.0);
    let mut reordered = false;
    for f in &frames[1..] {
        let cur = read(f);
        assert_eq!(cur.len(), n);
        reordered |= cur.id != prev.id;
        let at = |q: &spherode_core::Particles| {
            let mut m = vec![glam::Vec3A::ZERO; n];
            for (i, &id) in q.id.iter().enumerate() {
                m[id as usize % n] = q.position[i];
            }
            m
        };
        let (a, b) = (at(&prev), at(&cur));
        let vmax = cur.velocity.iter().map(|v| v.length()).fold(0.0, f32::max) + 1.0;
        for k in 0..n {
            assert!(
                (a[k] - b[k]).length() <= 2.0 * vmax * dt,
                "id {k} jumped {} m in one frame",
                (a[k] - b[k]).length()
            );
        }
        prev = cur;
    }
    assert!(reordered, "the solver reordered its arrays between frames");
    // ParaView: one dataset per frame with the frame's simulated time.
    let series = spherode_export::read_pvd(&dir.join("run/vtk/particles.pvd")).unwrap();
    let metrics = std::fs::read_to_string(dir.join("run/metrics.csv")).unwrap();
    let times: Vec<f64> = metrics
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(series.len(), times.len());
    for (e, t) in series.iter().zip(&times) {
        assert!((e.time - t).abs() < 1e-5, "{} vs {t}", e.time);
        assert!(dir.join("run/vtk").join(&e.file).is_file(), "{}", e.file);
    }
}

/// An ASCII STL of the tetrahedron in `TETRA_OBJ`.
const TETRA_STL: &str = "solid t
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0 1 0
vertex 1 0 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 1 0 0
vertex 0 0 1
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0 1
vertex 0 1 0
endloop
endfacet
facet normal 1 1 1
outer loop
vertex 1 0 0
vertex 0 1 0
vertex 0 0 1
endloop
endfacet
endsolid t
";

const TETRA_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

/// The same tetrahedron as an ASCII PLY mesh.
const TETRA_PLY: &str = "ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
";

#[test]
fn stl_and_ply_meshes_sample_like_the_obj_they_were_written_from() {
    let dir = fresh_dir("interchange", "stl");
    std::fs::write(dir.join("t.stl"), TETRA_STL).unwrap();
    std::fs::write(dir.join("t.obj"), TETRA_OBJ).unwrap();
    std::fs::write(dir.join("t.ply"), TETRA_PLY).unwrap();
    for mesh in ["t.obj", "t.stl", "t.ply"] {
        let out = format!("{mesh}.ply");
        ok(&spherode_in(
            &dir,
            &[
                "sample", mesh, "-n", "20000", "--seed", "3", "-o", &out, "-q",
            ],
        ));
    }
    let a = spherode_export::read_cloud_ply(&dir.join("t.obj.ply")).unwrap();
    for other in ["t.stl.ply", "t.ply.ply"] {
        let b = spherode_export::read_cloud_ply(&dir.join(other)).unwrap();
        same_statistics(&a, &b);
    }
}

/// Same triangles with the same areas: the same statistics (per-face shares, centroid).
fn same_statistics(a: &spherode_core::PointCloud, b: &spherode_core::PointCloud) {
    assert_eq!(a.positions.len(), b.positions.len());
    let stats = |c: &spherode_core::PointCloud| {
        let n = c.positions.len() as f32;
        let centroid = c.positions.iter().copied().sum::<glam::Vec3>() / n;
        let slanted = c
            .positions
            .iter()
            .filter(|p| p.x + p.y + p.z > 0.999)
            .count() as f32
            / n;
        (centroid, slanted)
    };
    let ((ca, sa), (cb, sb)) = (stats(a), stats(b));
    assert!((ca - cb).length() < 0.01, "{ca} vs {cb}");
    assert!((sa - sb).abs() < 0.02, "{sa} vs {sb}");
    // The slanted face holds √3/(3 + √3) of the area.
    let share = 3f32.sqrt() / (3.0 + 3f32.sqrt());
    assert!((sb - share).abs() < 0.02, "{sb} vs {share}");
}

#[test]
fn a_pipeline_runs_from_another_folder() {
    let dir = fresh_dir("interchange", "elsewhere");
    let pipeline = root().join("pipelines/spot_erosion.ron");
    let o = spherode_in(
        &dir,
        &[
            "run",
            pipeline.to_str().unwrap(),
            "--out",
            "spot",
            "-q",
            "--set",
            "run.duration=0.002",
            "--set",
            "render=None",
        ],
    );
    ok(&o);
    assert!(dir.join("spot/metrics.csv").is_file());
}
