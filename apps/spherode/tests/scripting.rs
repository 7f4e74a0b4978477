//! spherode in scripts: `--json` prints one object a parser reads (run, sample, bench,
//! compare), progress reaches a log as lines, and size warnings come before the work.

mod common;

use common::{fresh_dir, root, spherode_in};
use std::path::PathBuf;
use std::process::{Command, Output};

const TINY: &str = r#"(
    name: "tiny",
    seed: 3,
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.2, 0.12, 0.03)),
        spacing: 0.01,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.05, 0.1, 0.03))],
    ),
    run: (duration: 0.02, fps: 100.0),
)"#;

/// A fresh folder holding `tiny.ron`.
fn dir(name: &str) -> PathBuf {
    let d = fresh_dir("script", name);
    std::fs::write(d.join("tiny.ron"), TINY).unwrap();
    d
}

/// The one JSON object `o` printed on stdout (nothing else is allowed there).
fn json(o: &Output) -> serde_json::Value {
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "spherode failed: {err}");
    assert_eq!(out.trim().lines().count(), 1, "one line on stdout: {out}");
    serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("{e}: {out}"))
}

#[test]
fn run_json_is_the_summary_with_the_folder() {
    let d = dir("run");
    let v = json(&spherode_in(
        &d,
        &["run", "tiny.ron", "--out", "out", "--json"],
    ));
    assert_eq!(v["completed"], true);
    assert_eq!(v["name"], "tiny");
    assert_eq!(v["out"], "out");
    assert!(v["steps"].as_u64().unwrap() > 10, "{v}");
    assert!(v["steps_per_second"].as_f64().unwrap() > 0.0);
    assert_eq!(v["frames"].as_u64().unwrap(), 3);
    assert!(v["final"]["n_fluid"].as_u64().unwrap() > 100);
    assert!(
        v["surface"].is_null(),
        "no export.surface, no surface entry"
    );
    // The same figures as summary.json, which the run also wrote.
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(file["steps"], v["steps"]);
    assert_eq!(file["final"], v["final"]);
}

#[test]
fn sample_json_counts_the_points_written() {
    let d = dir("sample");
    let bunny = root().join("assets/bunny.obj");
    let args = [
        "sample",
        bunny.to_str().unwrap(),
        "-n",
        "2000",
        "-o",
        "b.ply",
        "--json",
    ];
    let v = json(&spherode_in(&d, &args));
    assert_eq!(v["points"], 2000);
    assert_eq!(v["sampler"], "alias");
    assert_eq!(v["output"], "b.ply");
    assert!(v["triangles"].as_u64().unwrap() > 1000);
    assert!(d.join("b.ply").is_file());
}

#[test]
fn bench_json_has_a_row_per_run() {
    let d = dir("bench");
    let v = json(&spherode_in(
        &d,
        &[
            "bench",
            "sph",
            "--particles",
            "2000",
            "--steps",
            "2",
            "--warmup",
            "1",
            "--neighbor-search",
            "sorted_grid",
            "--pressure-solver",
            "wcsph,iisph",
            "--json",
        ],
    ));
    assert_eq!(v["bench"], "sph");
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    assert_eq!(runs[0]["search"], "sorted_grid");
    assert!(runs[0]["steps_per_second"].as_f64().unwrap() > 0.0);
    assert!(runs[0]["ms_per_step"]["total"].as_f64().unwrap() > 0.0);
    // The implicit solver's iterations are a phase of their own; WCSPH has none.
    let pressure = |r: &serde_json::Value| r["ms_per_step"]["pressure"].as_f64().unwrap();
    assert_eq!(pressure(&runs[0]), 0.0, "{}", runs[0]);
    assert!(pressure(&runs[1]) > 0.0, "{}", runs[1]);

    let bunny = root().join("assets/bunny.obj");
    let v = json(&spherode_in(
        &d,
        &[
            "bench",
            "sample",
            "--mesh",
            bunny.to_str().unwrap(),
            "-n",
            "5000",
            "--repeat",
            "1",
            "--only",
            "alias,cdf",
            "--json",
        ],
    ));
    let rows = v["samplers"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1]["sampler"], "cdf");
    assert_eq!(rows[0]["points"], 5000);

    let v = json(&spherode_in(
        &d,
        &[
            "bench",
            "render",
            "--splats",
            "2000",
            "--frames",
            "1",
            "--width",
            "64",
            "--height",
            "48",
            "--renderers",
            "cpu_splat",
            "--json",
        ],
    ));
    assert_eq!(v["bench"], "render");
    assert_eq!(v["renderers"][0]["renderer"], "cpu_splat");
    assert!(v["renderers"][0]["m_splats_per_second"].as_f64().unwrap() > 0.0);
}

#[test]
fn compare_json_has_every_variant_with_its_columns() {
    let d = dir("compare");
    let v = json(&spherode_in(
        &d,
        &[
            "compare",
            "tiny.ron",
            "--vary",
            "sph.neighbor_search.kind=hash_grid,sorted_grid",
            "--steps",
            "5",
            "--repeat",
            "1",
            "--out",
            "cmp",
            "--json",
        ],
    ));
    assert_eq!(v["mode"], "simulation");
    assert_eq!(v["varied"][0]["key"], "sph.neighbor_search.kind");
    let rows = v["variants"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["variant"], "hash_grid");
    assert_eq!(rows[1]["variant"], "sorted_grid");
    for r in rows {
        assert_eq!(r["steps"], 5.0);
        assert!(r["ms_total"].as_f64().unwrap() > 0.0, "{r}");
        assert!(r["dam_break_Z"].is_null() || r["dam_break_Z"].is_number());
    }
    assert!(d.join("cmp/summary.csv").is_file());
}

#[test]
fn progress_reaches_a_log_as_lines() {
    let d = dir("progress");
    let o = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(["run", "tiny.ron", "--out", "out"])
        .current_dir(&d)
        .env("SPHERODE_PROGRESS_SECONDS", "0")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.contains("ETA")).collect();
    assert!(lines.len() >= 2, "no progress lines in: {err}");
    // `[00:00:00] tiny: 42% t=0.0084s dt=... vmax=... 812 steps/s, ETA 00:00:01`
    let l = lines[lines.len() / 2];
    assert!(
        l.starts_with('[') && l.contains("tiny: ") && l.contains("steps/s"),
        "{l}"
    );
    assert!(l.contains('%'), "{l}");
    // -q silences them.
    let o = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(["-q", "run", "tiny.ron", "--out", "out"])
        .current_dir(&d)
        .env("SPHERODE_PROGRESS_SECONDS", "0")
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(!String::from_utf8_lossy(&o.stderr).contains("ETA"));
}

#[test]
fn a_scene_or_a_sampling_too_large_is_warned_of_before_it_runs() {
    let d = dir("size");
    // validate builds nothing, so it can tell about a scene of 7 million particles at once.
    let o = spherode_in(
        &d,
        &["validate", "tiny.ron", "--set", "scene.spacing=0.0003"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let w = err
        .lines()
        .find(|l| l.starts_with("warning:"))
        .unwrap_or_else(|| panic!("{err}"));
    assert!(
        w.contains("scene.spacing = 0.0003") && w.contains("particles"),
        "{w}"
    );
    assert!(w.contains("GB") && w.contains("coarser spacing"), "{w}");
    // The shipped spacing earns none.
    let o = spherode_in(&d, &["validate", "tiny.ron"]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("warning"));
    // A sampling pipeline at the spacing the README once suggested for the bunny.
    let bunny = root().join("assets/bunny.obj");
    let sample = format!(
        r#"(sample: (mesh: {:?}, sampler: (kind: "volume"), spacing: 0.002))"#,
        bunny.to_str().unwrap()
    );
    std::fs::write(d.join("s.ron"), sample).unwrap();
    let o = spherode_in(&d, &["validate", "s.ron"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: sampling with volume at spacing 0.002 makes about"),
        "{err}"
    );
}
