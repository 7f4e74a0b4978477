//! Checkpoints that cannot lie: `--resume` refuses one written for another pipeline, one
//! whose contents no longer match their hash, `--set` keys that would change the physics,
//! and state whose arrays disagree in length or hold far-away positions, each with exit 1,
//! no panic, and the folder left as it was.

mod common;

use common::{fresh_dir, names, refused, spherode_in};
use std::path::{Path, PathBuf};

const TINY: &str = r#"(
    name: "tiny",
    seed: 3,
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.24, 0.16, 0.04)),
        spacing: 0.01,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.06, 0.12, 0.04))],
    ),
    run: (duration: 0.02, fps: 100.0, checkpoint_every: 1),
)"#;

/// A run folder holding a checkpoint at t = 0.02.
fn half_run(name: &str) -> (PathBuf, PathBuf) {
    let d = fresh_dir("checkpoint", name);
    std::fs::write(d.join("tiny.ron"), TINY).unwrap();
    let out = d.join("out");
    let o = spherode_in(
        &d,
        &["-q", "run", "tiny.ron", "--out", out.to_str().unwrap()],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("checkpoint.json").exists());
    (d, out)
}

/// Resumes `out` with `sets`, asserts a clean refusal that left the folder as it was, and
/// returns stderr.
fn resume_refused(d: &Path, out: &Path, sets: &[&str]) -> String {
    let before = names(out);
    let checkpoint = std::fs::read(out.join("checkpoint.json")).unwrap();
    let mut args = vec!["-q", "run", "--resume", out.to_str().unwrap()];
    for s in sets {
        args.extend(["--set", s]);
    }
    let err = refused(&spherode_in(d, &args));
    assert_eq!(names(out), before, "the folder changed: {err}");
    assert_eq!(
        std::fs::read(out.join("checkpoint.json")).unwrap(),
        checkpoint,
        "the checkpoint changed: {err}"
    );
    err
}

/// FNV-1a 64, as the checkpoint's content hash.
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Rewrites the checkpoint with `edit` applied to its state and a content hash that matches,
/// as a tool (or a bug) that writes consistent but wrong state would.
fn rewrite_state(out: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let path = out.join("checkpoint.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    edit(&mut v["state"]);
    let state = serde_json::to_string(&v["state"]).unwrap();
    let text = format!(
        "{{\"format\":2,\"step\":{},\"pipeline_hash\":{},\"content_hash\":\"{:016x}\",\"state\":{state}}}",
        v["step"],
        v["pipeline_hash"],
        fnv1a64(state.as_bytes())
    );
    std::fs::write(&path, text).unwrap();
}

#[test]
fn a_checkpoint_resumes_and_records_its_hashes() {
    let (d, out) = half_run("ok");
    let text = std::fs::read_to_string(out.join("checkpoint.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], 2);
    assert_eq!(v["step"], v["state"]["world"]["step"]);
    assert_eq!(v["pipeline_hash"].as_str().unwrap().len(), 16);
    // Longer is the one change a resume may make.
    let o = spherode_in(
        &d,
        &[
            "-q",
            "run",
            "--resume",
            out.to_str().unwrap(),
            "--set",
            "run.duration=0.03",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("particles/frame_00003.ply").exists());
}

#[test]
fn a_checkpoint_of_another_pipeline_is_refused() {
    let (d, out) = half_run("other_pipeline");
    let path = out.join("pipeline.ron");
    let ron = std::fs::read_to_string(&path).unwrap();
    assert!(ron.contains("seed: 3"), "{ron}");
    std::fs::write(&path, ron.replace("seed: 3", "seed: 4")).unwrap();
    let err = resume_refused(&d, &out, &[]);
    assert!(err.contains("another pipeline"), "{err}");
}

#[test]
fn a_damaged_checkpoint_is_refused() {
    let (d, out) = half_run("damaged");
    let path = out.join("checkpoint.json");
    let text = std::fs::read_to_string(&path).unwrap();
    // One digit of the first position, changed.
    let at = text.find("\"position\":[[").unwrap() + "\"position\":[[".len();
    let digit = text[at..].find(|c: char| c.is_ascii_digit()).unwrap() + at;
    let old = text.as_bytes()[digit];
    let new = if old == b'9' { '8' } else { (old + 1) as char };
    let mut edited = text.clone();
    edited.replace_range(digit..digit + 1, &new.to_string());
    std::fs::write(&path, &edited).unwrap();
    let err = resume_refused(&d, &out, &[]);
    assert!(err.contains("content hash"), "{err}");
}

#[test]
fn set_on_resume_that_changes_the_physics_is_refused() {
    let (d, out) = half_run("set");
    for set in ["sph.viscosity=0.5", "scene.spacing=0.02", "seed=9"] {
        let err = resume_refused(&d, &out, &[set]);
        assert!(
            err.contains("--resume") && err.contains("run.duration"),
            "{set}: {err}"
        );
    }
}

#[test]
fn arrays_of_the_wrong_length_or_far_positions_are_refused() {
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit, &str); 4] = [
        (
            "density_short",
            |s| {
                s["world"]["particles"]["density"]
                    .as_array_mut()
                    .unwrap()
                    .pop();
            },
            "particles.density",
        ),
        (
            "phase_empty",
            |s| s["world"]["particles"]["phase"] = serde_json::json!([]),
            "particles.phase",
        ),
        (
            "far",
            |s| s["world"]["particles"]["position"][0] = serde_json::json!([3e38, 0.0, 0.0]),
            "particle 0",
        ),
        (
            "step",
            |s| s["world"]["step"] = serde_json::json!(1_000_000),
            "step",
        ),
    ];
    for (name, edit, want) in cases {
        let (d, out) = half_run(name);
        rewrite_state(&out, edit);
        let err = resume_refused(&d, &out, &[]);
        assert!(
            err.contains("damaged checkpoint") && err.contains(want),
            "{name}: {err}"
        );
    }
}
