//! The CLI as a user meets it: exit codes, messages, and every shipped pipeline validating.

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
