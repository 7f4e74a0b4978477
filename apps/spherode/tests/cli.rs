//! The CLI as a user meets it: exit codes, messages, and every shipped pipeline validating.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn spherode(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("spherode runs")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into(),
        String::from_utf8_lossy(&o.stderr).into(),
    )
}

fn temp_file(name: &str, content: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spherode-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

#[test]
fn stages_lists_every_kind() {
    let o = spherode(&["stages"]);
    assert!(o.status.success());
    let (out, _) = text(&o);
    for name in [
        "sampler:",
        "alias",
        "poisson_disk",
        "volume",
        "neighbor_search:",
        "sorted_grid",
        "hash_grid",
        "brute_force",
        "kernel:",
        "poly6",
        "spiky",
        "cubic_spline",
        "eos:",
        "tait",
        "integrator:",
        "leapfrog",
        "renderer:",
        "cpu_splat",
        "splat",
        "erosion:",
        "shear_threshold",
        "exporter:",
        "ply",
        "surface:",
        "splashsurf",
    ] {
        assert!(out.contains(name), "`stages` lacks {name}:\n{out}");
    }
}

#[test]
fn every_shipped_pipeline_validates() {
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("pipelines")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            let rel = path
                .strip_prefix(root())
                .unwrap()
                .to_str()
                .unwrap()
                .to_string();
            let o = spherode(&["validate", &rel]);
            let (_, err) = text(&o);
            assert!(o.status.success(), "{rel} does not validate: {err}");
            n += 1;
        }
    }
    assert!(n >= 4, "expected the shipped pipelines, found {n}");
}

#[test]
fn validate_prints_the_resolved_pipeline_and_honours_set() {
    let o = spherode(&[
        "validate",
        "pipelines/dam_break.ron",
        "--set",
        "sph.neighbor_search.kind=hash_grid",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(out.contains("\"hash_grid\""), "{out}");
    assert!(
        out.contains("rest_density"),
        "defaults are filled in: {out}"
    );
}

#[test]
fn bad_set_path_is_refused() {
    let o = spherode(&[
        "validate",
        "pipelines/dam_break.ron",
        "--set",
        "sph.spaceing=1",
    ]);
    assert!(!o.status.success());
    let (_, err) = text(&o);
    assert!(err.contains("unknown key 'spaceing'"), "{err}");
}

#[test]
fn a_neighbor_skin_outside_0_to_1_is_refused_by_its_key() {
    for bad in ["-0.1", "1.5", "NaN"] {
        let o = spherode(&[
            "validate",
            "pipelines/dam_break.ron",
            "--set",
            &format!("sph.neighbor_skin={bad}"),
        ]);
        assert!(!o.status.success(), "{bad} accepted");
        let (_, err) = text(&o);
        assert!(
            err.contains("sph.neighbor_skin must be in [0, 1]"),
            "{bad}: {err}"
        );
    }
}

#[test]
fn malformed_ron_fails_with_line_and_column() {
    let cases = [
        (
            "missing_paren.ron",
            "(\n  name: \"x\",\n  seed: 1,\n",
            "missing_paren.ron:4:",
        ),
        (
            "wrong_type.ron",
            "(\n  name: \"x\",\n  seed: \"one\",\n)",
            "wrong_type.ron:3:",
        ),
        (
            "unknown_key.ron",
            "(\n  nmae: \"x\",\n)",
            "unknown_key.ron:2:",
        ),
    ];
    for (name, content, expect) in cases {
        let p = temp_file(name, content);
        let o = spherode(&["validate", p.to_str().unwrap()]);
        assert!(!o.status.success(), "{name} should fail");
        let (_, err) = text(&o);
        assert!(err.contains(expect), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

#[test]
fn unknown_stage_name_lists_the_known_ones() {
    let p = temp_file(
        "unknown_stage.ron",
        "(scene: (fluid: [(min: (0.1,0.1,0.1), max: (0.3,0.3,0.3))]), sph: (neighbor_search: (kind: \"sortedgrid\")))",
    );
    let o = spherode(&["validate", p.to_str().unwrap()]);
    assert!(!o.status.success());
    let (_, err) = text(&o);
    assert!(
        err.contains(
            "unknown neighbor_search 'sortedgrid'; known: brute_force, hash_grid, sorted_grid"
        ),
        "{err}"
    );
}

#[test]
fn physically_impossible_pipeline_is_refused() {
    let p = temp_file(
        "outside.ron",
        "(scene: (domain: (min: (0,0,0), max: (1,1,1)), fluid: [(min: (0.5,0.5,0.5), max: (1.5,0.9,0.9))]))",
    );
    let o = spherode(&["validate", p.to_str().unwrap()]);
    assert!(!o.status.success());
    let (_, err) = text(&o);
    assert!(err.contains("not inside the domain"), "{err}");
}

#[test]
fn missing_file_is_an_error_not_a_panic() {
    let o = spherode(&["validate", "pipelines/does_not_exist.ron"]);
    assert!(!o.status.success());
    let (_, err) = text(&o);
    assert!(err.contains("does_not_exist.ron"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Runs spherode with its stdout on a pipe whose reader is already gone, so the first write
/// fails with a broken pipe, every time.
fn spherode_into_closed_pipe(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .current_dir(root())
        .stdout(writer)
        .output()
        .expect("spherode runs")
}

/// `spherode ARGS | head -1`, as a shell runs it; returns spherode's output (stderr) and
/// status, and head's one line.
fn spherode_into_head(args: &[&str]) -> (Output, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .current_dir(root())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let head = Command::new("head")
        .arg("-1")
        .stdin(child.stdout.take().unwrap())
        .output()
        .unwrap();
    let o = child.wait_with_output().unwrap();
    (o, String::from_utf8_lossy(&head.stdout).into())
}

#[test]
fn a_closed_stdout_pipe_ends_quietly_with_exit_0() {
    for args in [
        &["stages"][..],
        &["validate", "pipelines/dam_break.ron"][..],
    ] {
        let o = spherode_into_closed_pipe(args);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!err.contains("Broken pipe"), "{args:?}: {err}");
        assert!(!err.contains("error"), "{args:?}: {err}");

        let (o, first) = spherode_into_head(args);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?} | head -1: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{err}"
        );
        assert!(!first.is_empty(), "{args:?} | head -1 printed nothing");
    }
}

#[test]
fn a_full_stdout_is_an_error_naming_stdout() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("no /dev/full here; skipped");
        return;
    };
    let o = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .arg("stages")
        .stdout(full)
        .output()
        .unwrap();
    let err = common::refused(&o);
    let named = err.contains("stdout") && err.contains("No space left on device");
    assert!(named, "{err}");
}

#[test]
fn an_os_error_is_printed_once() {
    let o = spherode(&["validate", "pipelines/does_not_exist.ron"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("does_not_exist.ron"), "{err}");
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
}

#[test]
fn validate_names_the_key_of_a_missing_mesh() {
    let p = temp_file(
        "missing_mesh.ron",
        &common::solid_pipeline("no_such_mesh.obj"),
    );
    let o = spherode(&["validate", p.to_str().unwrap()]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("scene.solids[0].mesh") && err.contains("no_such_mesh.obj"),
        "{err}"
    );
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    assert!(
        out.is_empty(),
        "nothing printed for a refused pipeline: {out}"
    );
}

/// `validate` resolves the solver as a run would: an unknown pressure solver and a setting
/// the chosen backend would not honour are refused with the key, before any run.
#[test]
fn validate_refuses_what_the_solver_would_refuse() {
    let dam = "pipelines/dam_break.ron";
    let o = spherode(&[
        "validate",
        dam,
        "--set",
        "sph.pressure_solver.kind=\"nope\"",
    ]);
    let err = common::refused(&o);
    assert!(err.contains("nope") && err.contains("dfsph"), "{err}");
    // The dam break runs on the GPU as it is, DFSPH included, and so does the eroding demo.
    let o = spherode(&["validate", dam, "--set", "sph.backend=\"wgpu\""]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = spherode(&[
        "validate",
        dam,
        "--set",
        "sph.backend=\"wgpu\"",
        "--set",
        "sph.pressure_solver.kind=\"dfsph\"",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = spherode(&[
        "validate",
        "pipelines/spot_erosion.ron",
        "--set",
        "sph.backend=\"wgpu\"",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = spherode(&[
        "validate",
        "pipelines/spot_erosion.ron",
        "--set",
        "sph.backend=\"wgpu\"",
        "--set",
        "sph.integrator.kind=\"nope\"",
    ]);
    let err = common::refused(&o);
    assert!(err.contains("nope"), "{err}");
}

/// `--plugin NAME` without a slash is the file NAME in the current folder, the one that was
/// checked: a junk `libm.so.6` there is refused as not a library, and the system's libm is
/// never loaded in its place.
#[test]
fn a_bare_plugin_name_is_the_file_in_the_current_folder() {
    let dir = std::env::temp_dir().join(format!("spherode-cli-{}-plugin", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("libm.so.6"), b"not a library").unwrap();
    let o = common::spherode_in(&dir, &["--plugin", "libm.so.6", "stages"]);
    let err = common::refused(&o);
    assert!(err.contains("not a loadable library"), "{err}");
}
