//! `spherode run` end to end on a small dam break: outputs, resume, Ctrl-C, blow-up guard,
//! output folders and the files a pipeline names.

mod common;

use common::{names, refused, solid_pipeline, spherode_in};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const TINY: &str = r#"(
    name: "tiny",
    seed: 3,
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.24, 0.16, 0.04)),
        spacing: 0.01,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.06, 0.12, 0.04))],
    ),
    run: (duration: 0.06, fps: 100.0),
    render: Some((renderer: (kind: "cpu_splat"), width: 96, height: 64, video: false)),
)"#;

fn spherode(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .output()
        .expect("spherode runs")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spherode-run-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write_pipeline(d: &Path) -> String {
    let p = d.join("tiny.ron");
    std::fs::write(&p, TINY).unwrap();
    p.to_str().unwrap().to_string()
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "spherode failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn run_writes_every_output() {
    let d = dir("outputs");
    let pipeline = write_pipeline(&d);
    let out = d.join("out");
    ok(&spherode(&[
        "-q",
        "run",
        &pipeline,
        "--out",
        out.to_str().unwrap(),
    ]));
    for f in [
        "pipeline.ron",
        "metrics.csv",
        "summary.json",
        "particles/frame_00000.ply",
        "frames/frame_00000.png",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let rows: Vec<&str> = metrics.lines().collect();
    assert!(rows[0].starts_with("frame,time,steps,dt,n_fluid,n_solid,n_sediment,kinetic_energy,max_speed,density_error,ms_per_step"));
    assert_eq!(
        rows.len(),
        1 + 7,
        "frames at t = 0, 0.01, ..., 0.06:\n{metrics}"
    );
    let last: Vec<&str> = rows[7].split(',').collect();
    assert!(last[1].parse::<f64>().unwrap() >= 0.06 - 1e-9);
    assert!(
        last[8].parse::<f64>().unwrap() > 0.1,
        "the column collapses: {}",
        rows[7]
    );
    assert!(out.join("particles/frame_00006.ply").exists());
    // The written pipeline is the resolved one and runs again as it is.
    let resolved = out.join("pipeline.ron");
    ok(&spherode(&["validate", resolved.to_str().unwrap()]));
}

#[test]
fn resume_equals_an_uninterrupted_run() {
    let d = dir("resume");
    let pipeline = write_pipeline(&d);
    let full = d.join("full");
    let half = d.join("half");
    ok(&spherode(&[
        "-q",
        "run",
        &pipeline,
        "--out",
        full.to_str().unwrap(),
    ]));
    ok(&spherode(&[
        "-q",
        "run",
        &pipeline,
        "--out",
        half.to_str().unwrap(),
        "--set",
        "run.duration=0.03",
        "--set",
        "run.checkpoint_every=1",
    ]));
    assert!(half.join("checkpoint.json").exists());
    ok(&spherode(&[
        "-q",
        "run",
        "--resume",
        half.to_str().unwrap(),
        "--set",
        "run.duration=0.06",
    ]));
    let a = std::fs::read(full.join("particles/frame_00006.ply")).unwrap();
    let b = std::fs::read(half.join("particles/frame_00006.ply")).unwrap();
    assert!(a == b, "resumed run differs from the uninterrupted one");
}

/// `spherode -q run PIPELINE --out OUT --set SET` in the background, stderr captured.
fn spawn_run(pipeline: &str, out: &Path, set: &str) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args([
            "-q",
            "run",
            pipeline,
            "--out",
            out.to_str().unwrap(),
            "--set",
            set,
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn ctrl_c_writes_a_checkpoint_and_exits_130() {
    let d = dir("ctrlc");
    let pipeline = write_pipeline(&d);
    let out = d.join("out");
    let mut child = spawn_run(&pipeline, &out, "run.duration=100");
    // Wait until the run is under way (its first frame exists), then interrupt it.
    for _ in 0..600 {
        if out.join("metrics.csv").exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130), "Ctrl-C exits 130, got {status}");
    assert!(out.join("checkpoint.json").exists());
    assert!(!out.join("checkpoint.json.tmp").exists());
}

/// Ctrl-C while the world is being set up (here: settled for far longer than anyone waits)
/// stops at once with 130 instead of being ignored until the first step.
#[test]
fn ctrl_c_during_set_up_exits_130_at_once() {
    let d = dir("ctrlc_setup");
    let pipeline = write_pipeline(&d);
    let out = d.join("out");
    let child = spawn_run(&pipeline, &out, "scene.settle=1000");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let pid = child.id().to_string();
    let sent = std::time::Instant::now();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{:?}", o.status);
    assert!(
        sent.elapsed() < std::time::Duration::from_secs(10),
        "took {:?} to stop",
        sent.elapsed()
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("interrupted during set-up"), "{err}");
    assert!(!out.join("metrics.csv").exists());
}

#[test]
fn blow_up_stops_with_step_and_particle() {
    let d = dir("blowup");
    let pipeline = write_pipeline(&d);
    let out = d.join("out");
    let o = spherode(&[
        "-q",
        "run",
        &pipeline,
        "--out",
        out.to_str().unwrap(),
        "--set",
        "sph.time_step.adaptive=false",
        "--set",
        "sph.time_step.dt=0.01",
        "--set",
        "sph.max_speed=20",
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("blew up at step") && err.contains("particle"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    // Frames written before the blow-up are complete files.
    assert!(out.join("metrics.csv").exists());
}

#[test]
fn a_solid_mesh_that_is_not_closed_is_refused() {
    let d = dir("open_mesh");
    // A box missing its top face.
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
               f 1 3 2\nf 1 4 3\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
    let mesh = d.join("open_box.obj");
    std::fs::write(&mesh, obj).unwrap();
    let pipeline = d.join("open.ron");
    std::fs::write(&pipeline, solid_pipeline(mesh.to_str().unwrap())).unwrap();
    let o = spherode(&[
        "-q",
        "run",
        pipeline.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("open_box.obj") && err.contains("closed"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_non_empty_out_folder_is_refused_unless_force() {
    let d = dir("force");
    let pipeline = write_pipeline(&d);
    let out = d.join("out");
    std::fs::create_dir_all(out.join("mine")).unwrap();
    std::fs::write(out.join("notes.txt"), "keep me").unwrap();
    let o = out.to_str().unwrap();
    let err = refused(&spherode(&["-q", "run", &pipeline, "--out", o]));
    assert!(
        err.contains("not empty") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(names(&out), ["mine", "notes.txt"], "nothing written");

    ok(&spherode(&["-q", "run", &pipeline, "--out", o, "--force"]));
    assert!(!out.join("notes.txt").exists() && !out.join("mine").exists());
    assert!(out.join("summary.json").exists());

    // The same pipeline again into its own run folder is a rerun, not a clash.
    ok(&spherode(&["-q", "run", &pipeline, "--out", o]));
    // Another pipeline (here another duration) is not.
    let other = [
        "-q",
        "run",
        &pipeline,
        "--out",
        o,
        "--set",
        "run.duration=0.03",
    ];
    let err = refused(&spherode(&other));
    assert!(err.contains("no run of this pipeline"), "{err}");
    let resolved = std::fs::read_to_string(out.join("pipeline.ron")).unwrap();
    assert!(resolved.contains("duration: 0.06"), "{resolved}");
}

#[test]
fn force_does_not_empty_the_folder_it_runs_in() {
    let d = dir("force_cwd");
    let pipeline = write_pipeline(&d);
    let err = refused(&spherode_in(
        &d,
        &["-q", "run", &pipeline, "--out", ".", "--force"],
    ));
    assert!(err.contains("--force would delete"), "{err}");
    assert_eq!(names(&d), ["tiny.ron"]);
}

#[test]
fn a_pipeline_name_cannot_leave_out() {
    let d = dir("escape");
    let cwd = d.join("a").join("b");
    std::fs::create_dir_all(&cwd).unwrap();
    let pipeline = write_pipeline(&d);
    for name in ["../../escaped", "/tmp/escaped", "x/../..", ".."] {
        let set = format!("name={name:?}");
        let err = refused(&spherode_in(&cwd, &["-q", "run", &pipeline, "--set", &set]));
        assert!(
            err.contains("pipeline name") && err.contains("--out"),
            "{err}"
        );
    }
    assert!(!d.join("escaped").exists());
    assert!(names(&cwd).is_empty(), "nothing written: {:?}", names(&cwd));
}

#[test]
fn run_refuses_a_pipeline_whose_mesh_is_missing_before_writing() {
    let d = dir("missing_mesh");
    let pipeline = d.join("missing.ron");
    std::fs::write(&pipeline, solid_pipeline("gone.obj")).unwrap();
    let out = d.join("out");
    let err = refused(&spherode(&[
        "-q",
        "run",
        pipeline.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        err.contains("scene.solids[0].mesh") && err.contains("gone.obj"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written for a refused pipeline");
}
