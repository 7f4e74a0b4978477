//! Resource limits are decided from the estimate before anything is allocated: a request past
//! them is refused at once (exit 1, no panic, nothing written) with a small peak memory, and
//! numbers that are not finite or absurd are refused by `validate` with the key named.

mod common;

use common::{fresh_dir, names, refused, root, spherode_in};
use std::path::Path;
use std::process::{Command, Output};

/// Peak memory a refusal may reach.
const PEAK_LIMIT_KB: u64 = 100_000;

/// Runs `spherode args` in `cwd` under `/usr/bin/time -v` where there is one, and returns
/// the output and the child's peak resident memory in kB (GNU time's "Maximum resident set
/// size"). Without GNU time the run goes on without a peak (None), so the refusal itself is
/// still checked.
fn spherode_peak(cwd: &Path, args: &[&str]) -> (Output, Option<u64>) {
    let time = Path::new("/usr/bin/time");
    if !time.exists() {
        return (spherode_in(cwd, args), None);
    }
    let o = Command::new(time)
        .arg("-v")
        .arg(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("time runs spherode");
    let err = String::from_utf8_lossy(&o.stderr);
    let peak = err
        .lines()
        .find_map(|l| l.trim().strip_prefix("Maximum resident set size (kbytes):"))
        .and_then(|v| v.trim().parse().ok());
    assert!(peak.is_some(), "GNU time printed no peak: {err}");
    // time exits with the child's code.
    (o, peak)
}

/// Asserts a refusal with a small peak and returns stderr.
fn refused_small(cwd: &Path, args: &[&str]) -> String {
    let (o, peak) = spherode_peak(cwd, args);
    let err = refused(&o);
    if let Some(kb) = peak {
        assert!(kb < PEAK_LIMIT_KB, "peak {kb} kB for {args:?}: {err}");
    }
    err
}

fn pipeline(name: &str) -> String {
    root()
        .join("pipelines")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

#[test]
fn sampling_ten_billion_points_is_refused_before_allocating() {
    let d = fresh_dir("limits", "sample_count");
    let bunny = root().join("assets/bunny.obj");
    let err = refused_small(
        &d,
        &[
            "sample",
            bunny.to_str().unwrap(),
            "-n",
            "10000000000",
            "-o",
            "b.ply",
        ],
    );
    assert!(
        err.contains("10,000,000,000 points") && err.contains("--max-memory"),
        "{err}"
    );
    assert!(names(&d).is_empty(), "left behind: {:?}", names(&d));
}

#[test]
fn a_volume_spacing_too_fine_is_refused_before_allocating() {
    let d = fresh_dir("limits", "sample_spacing");
    let bunny = root().join("assets/bunny.obj");
    let args = [
        "sample",
        bunny.to_str().unwrap(),
        "--sampler",
        "volume",
        "--spacing",
        "0.00001",
        "-o",
        "b.ply",
    ];
    let err = refused_small(&d, &args);
    assert!(err.contains("--spacing 0.00001"), "{err}");
    assert!(names(&d).is_empty(), "left behind: {:?}", names(&d));
}

#[test]
fn max_memory_and_max_particles_lower_the_limit() {
    let d = fresh_dir("limits", "flags");
    let bunny = root().join("assets/bunny.obj");
    let b = bunny.to_str().unwrap();
    // 1000 points at 24 B is 24 kB: fine by default, refused under 10 kB or 500 points.
    let err = refused_small(
        &d,
        &[
            "sample",
            b,
            "-n",
            "1000",
            "--max-memory",
            "10000",
            "-o",
            "b.ply",
        ],
    );
    assert!(err.contains("--max-memory 10000"), "{err}");
    let err = refused_small(
        &d,
        &[
            "sample",
            b,
            "-n",
            "1000",
            "--max-particles",
            "500",
            "-o",
            "b.ply",
        ],
    );
    assert!(err.contains("--max-particles"), "{err}");
    assert!(names(&d).is_empty());
    let dam = pipeline("dam_break.ron");
    let err = refused_small(&d, &["validate", &dam, "--max-particles", "1000"]);
    assert!(err.contains("particles"), "{err}");
    let out = d.join("run");
    let err = refused_small(
        &d,
        &[
            "run",
            &dam,
            "--out",
            out.to_str().unwrap(),
            "--max-memory",
            "1000000",
        ],
    );
    assert!(err.contains("--max-memory 1000000"), "{err}");
    assert!(!out.exists(), "run made its folder before refusing");
}

#[test]
fn validate_reports_the_estimate() {
    let d = fresh_dir("limits", "report");
    let o = spherode_in(&d, &["validate", &pipeline("dam_break.ron")]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("particles, about") && err.contains("limit"),
        "{err}"
    );
}

#[test]
fn a_scene_too_fine_or_too_big_is_refused_and_run_leaves_nothing() {
    let d = fresh_dir("limits", "scene");
    let dam = pipeline("dam_break.ron");
    for set in ["scene.spacing=0.00001", "scene.domain.max=(1e30,1e30,1e30)"] {
        let err = refused_small(&d, &["validate", &dam, "--set", set]);
        assert!(err.contains("refused before allocating"), "{set}: {err}");
        let out = d.join("out");
        let err = refused_small(
            &d,
            &["run", &dam, "--out", out.to_str().unwrap(), "--set", set],
        );
        assert!(err.contains("refused before allocating"), "{set}: {err}");
        assert!(!out.exists(), "{set}: run made its folder before refusing");
    }
    assert!(names(&d).is_empty(), "left behind: {:?}", names(&d));
}

#[test]
fn numbers_that_are_not_finite_or_absurd_are_refused_with_the_key() {
    let d = fresh_dir("limits", "finite");
    let dam = pipeline("dam_break.ron");
    for (set, key) in [
        ("scene.spacing=0.0", "scene.spacing"),
        ("scene.spacing=-0.01", "scene.spacing"),
        ("scene.spacing=inf", "scene.spacing"),
        ("scene.spacing=NaN", "scene.spacing"),
        ("scene.domain.max=(inf,1.0,1.0)", "scene.domain"),
        ("scene.domain.min=(-inf,0.0,0.0)", "scene.domain"),
        ("run.duration=inf", "run.duration"),
        ("run.duration=NaN", "run.duration"),
        ("sph.boundary.layers=17", "sph.boundary.layers"),
    ] {
        let err = refused_small(&d, &["validate", &dam, "--set", set]);
        assert!(err.contains(key), "{set}: {err}");
    }
    assert!(names(&d).is_empty());
}

/// `compare` checks every variant and `bench sph` every particle count before the first runs:
/// a variant too fine is refused at once, naming it, and nothing is measured.
#[test]
fn compare_and_bench_refuse_a_variant_past_the_limits_up_front() {
    let d = fresh_dir("limits", "compare");
    let dam = pipeline("dam_break.ron");
    let out = d.join("cmp");
    let err = refused_small(
        &d,
        &[
            "compare",
            &dam,
            "--vary",
            "scene.spacing=0.02,0.00001",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert!(err.contains("0.00001") || err.contains("1e-5"), "{err}");
    assert!(!out.exists(), "compare made its folder before refusing");
    let err = refused_small(
        &d,
        &[
            "bench",
            "sph",
            "--particles",
            "1000,1000000",
            "--max-particles",
            "100000",
        ],
    );
    assert!(err.contains("--particles 1000000"), "{err}");
}

/// 200 collinear points took 32 s to render at 96×64 (normal estimation searched shell after
/// shell of empty cells); they render like any small cloud now.
#[test]
fn two_hundred_collinear_points_render() {
    let d = fresh_dir("limits", "collinear");
    let mut ply = String::from(
        "ply\nformat ascii 1.0\nelement vertex 200\nproperty float x\nproperty float y\n\
         property float z\nend_header\n",
    );
    for i in 0..200 {
        ply.push_str(&format!("{} 0 0\n", i as f32 * 0.01));
    }
    std::fs::write(d.join("line.ply"), ply).unwrap();
    let o = spherode_in(
        &d,
        &[
            "render",
            "line.ply",
            "--renderer",
            "cpu_splat",
            "--width",
            "96",
            "--height",
            "64",
            "-o",
            "line.png",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(d.join("line.png").exists());
}
