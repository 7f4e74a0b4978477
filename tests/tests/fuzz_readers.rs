//! Mutation fuzzing of every reader a user's file reaches (OBJ, STL and PLY meshes, PLY
//! clouds and particle snapshots, RON pipelines, checkpoints): valid files with bytes
//! flipped, inserted, deleted or cut, and pure noise. Every outcome must be a value or an
//! error, never a panic (a panic fails the property).
//!
//! `cargo test -p spherode-tests --test fuzz_readers` runs 64 cases per reader (seconds);
//! `SPHERODE_FUZZ_SECONDS=60 cargo test -p spherode-tests --test fuzz_readers` keeps each
//! reader going for a minute (what `.ci/run` does), and longer budgets run longer campaigns.
//! Each test prints how many cases it ran; a failure panics with the shrunk input.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Cases per batch (`PROPTEST_CASES`, 64 by default).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(64)
}

/// How long each reader is fuzzed (`SPHERODE_FUZZ_SECONDS`); without it, one batch.
fn budget() -> Option<Duration> {
    std::env::var("SPHERODE_FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .map(Duration::from_secs_f64)
}

/// Runs `test` on inputs from `strategy` in batches of `batch` until the time budget is spent
/// (one batch without one); a panicking case fails with proptest's shrunk input.
fn fuzz<S: Strategy>(name: &str, batch: u32, strategy: S, test: impl Fn(S::Value)) {
    let start = Instant::now();
    let config = Config {
        cases: batch,
        failure_persistence: None,
        ..Config::default()
    };
    let mut total = 0u64;
    for round in 0u64.. {
        // A runner counts its cases: each batch gets a fresh one, seeded by its round (the
        // same campaign every time, so a failure found once is found again).
        let mut seed = [0u8; 32];
        seed[..8].copy_from_slice(&round.to_le_bytes());
        seed[8..16].copy_from_slice(&(name.len() as u64).to_le_bytes());
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &seed);
        let mut runner = TestRunner::new_with_rng(config.clone(), rng);
        if let Err(e) = runner.run(&strategy, |v| {
            test(v);
            Ok(())
        }) {
            panic!("{name}: {e}");
        }
        total += batch as u64;
        match budget() {
            Some(b) if start.elapsed() < b => continue,
            _ => break,
        }
    }
    eprintln!(
        "{name}: {total} cases in {:.1} s, none failed",
        start.elapsed().as_secs_f64()
    );
}

/// One edit to a byte string.
#[derive(Debug, Clone)]
enum Edit {
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    Truncate(usize),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let edit = prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Flip(i, b)),
        (
            any::<usize>(),
            proptest::collection::vec(any::<u8>(), 1..16)
        )
            .prop_map(|(i, b)| Edit::Insert(i, b)),
        (any::<usize>(), 1usize..64).prop_map(|(i, n)| Edit::Delete(i, n)),
        any::<usize>().prop_map(Edit::Truncate),
    ];
    proptest::collection::vec(edit, 1..8)
}

fn mutate(seed: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for e in edits {
        let n = b.len().max(1);
        match e {
            Edit::Flip(i, v) if !b.is_empty() => b[i % n] ^= v | 1,
            Edit::Insert(i, v) => {
                let at = i % (b.len() + 1);
                b.splice(at..at, v.iter().copied());
            }
            Edit::Delete(i, k) if !b.is_empty() => {
                let at = i % n;
                let end = (at + k).min(b.len());
                b.drain(at..end);
            }
            Edit::Truncate(i) => b.truncate(i % (b.len() + 1)),
            _ => {}
        }
    }
    b
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spherode-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

const OBJ: &str =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 3//1 2//1\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

/// A binary STL of one triangle.
fn stl() -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend(1u32.to_le_bytes());
    for v in [0f32, 0., 1., 0., 0., 0., 1., 0., 0., 0., 1., 0.] {
        b.extend(v.to_le_bytes());
    }
    b.extend([0u8, 0]);
    b
}

const PLY_MESH: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

#[test]
fn mesh_readers_never_panic() {
    fuzz(
        "mesh readers",
        cases(),
        (0usize..3, edits()),
        |(which, e)| {
            let seed: Vec<u8> = match which {
                0 => OBJ.as_bytes().to_vec(),
                1 => stl(),
                _ => PLY_MESH.as_bytes().to_vec(),
            };
            let name = ["m.obj", "m.stl", "m.ply"][which];
            let _ = spherode_sampling::parse_mesh(&mutate(&seed, &e), Path::new(name));
        },
    );
}

#[test]
fn noise_is_no_mesh_and_no_panic() {
    let noise = proptest::collection::vec(any::<u8>(), 0..512);
    fuzz("noise as a mesh", cases(), noise, |bytes| {
        for name in ["n.obj", "n.stl", "n.ply", "n"] {
            let _ = spherode_sampling::parse_mesh(&bytes, Path::new(name));
        }
    });
}

#[test]
fn pipeline_reader_never_panics() {
    let seed = std::fs::read(spherode_tests::root_file("pipelines/dam_break.ron")).unwrap();
    fuzz("pipeline reader", cases(), edits(), |e| {
        let bytes = mutate(&seed, &e);
        if let Ok(text) = std::str::from_utf8(&bytes) {
            if let Ok(p) = spherode_core::pipeline::parse_pipeline(text, Path::new("fuzz.ron")) {
                let _ = spherode_core::pipeline::validate_physics(&p);
            }
        }
    });
}

/// A small binary particle snapshot and point cloud written by the exporters, as seeds.
fn snapshot_seeds() -> (Vec<u8>, Vec<u8>) {
    let mut p = spherode_core::Particles::default();
    for i in 0..5 {
        p.push(
            glam::Vec3A::new(i as f32, 0.0, 0.0),
            glam::Vec3A::ZERO,
            1.0,
            spherode_core::Phase::Fluid,
        );
    }
    let cloud = spherode_core::PointCloud {
        positions: (0..5)
            .map(|i| glam::Vec3::new(i as f32, 1.0, 0.0))
            .collect(),
        normals: vec![glam::Vec3::Y; 5],
        colors: None,
    };
    let c = scratch("seed_cloud.ply");
    spherode_export::write_cloud_ply(&c, &cloud, false).unwrap();
    let reg = spherode_run::builtin_registry();
    let dir = scratch("seed_run");
    let mut e = reg
        .create::<spherode_core::registry::ExporterKind>("ply", &ron::Value::Unit)
        .unwrap();
    let frame = spherode_core::Frame {
        index: 0,
        time: 0.0,
        steps: 0,
        particles: &p,
        spacing: 1.0,
    };
    e.write(&frame, &dir).unwrap();
    (
        std::fs::read(dir.join("particles/frame_00000.ply")).unwrap(),
        std::fs::read(c).unwrap(),
    )
}

#[test]
fn ply_readers_never_panic() {
    let (snapshot, cloud) = snapshot_seeds();
    fuzz(
        "PLY readers",
        cases(),
        (0usize..2, edits()),
        |(which, e)| {
            let path = scratch(&format!("fuzz_{which}.ply"));
            if which == 0 {
                std::fs::write(&path, mutate(&snapshot, &e)).unwrap();
                let _ = spherode_export::read_particles_ply(&path);
            } else {
                std::fs::write(&path, mutate(&cloud, &e)).unwrap();
                let _ = spherode_export::read_cloud_ply(&path);
            }
        },
    );
}

/// A checkpoint of a few steps of a small dam break, as the seed.
fn checkpoint_seed() -> Vec<u8> {
    let mut p = spherode_core::pipeline::load_pipeline(&spherode_tests::root_file(
        "pipelines/dam_break.ron",
    ))
    .unwrap();
    p.scene.spacing *= 2.0;
    let reg = spherode_run::builtin_registry();
    let mut sim = spherode_run::Simulation::without_outputs(p, &reg).unwrap();
    for _ in 0..3 {
        sim.step().unwrap();
    }
    let dir = scratch("seed_checkpoint");
    std::fs::create_dir_all(&dir).unwrap();
    spherode_run::checkpoint::save(&dir, &sim.checkpoint().unwrap()).unwrap();
    std::fs::read(dir.join(spherode_run::checkpoint::FILE)).unwrap()
}

#[test]
fn checkpoint_reader_never_panics() {
    static SEED: OnceLock<Vec<u8>> = OnceLock::new();
    let seed = SEED.get_or_init(checkpoint_seed);
    let dir = scratch("fuzz_checkpoint");
    std::fs::create_dir_all(&dir).unwrap();
    fuzz("checkpoint reader", cases() / 4 + 1, edits(), |e| {
        std::fs::write(dir.join(spherode_run::checkpoint::FILE), mutate(seed, &e)).unwrap();
        let _ = spherode_run::checkpoint::load(&dir);
    });
}
