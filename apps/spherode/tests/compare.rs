//! `spherode compare` end to end: one row per combination, errors that list valid choices,
//! a report that says where the numbers come from.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENE: &str = r#"(
    name: "cmp",
    seed: 3,
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.2, 0.12, 0.03)),
        spacing: 0.01,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.05, 0.1, 0.03))],
    ),
    render: Some((renderer: (kind: "cpu_splat"), width: 64, height: 48, video: false)),
)"#;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn spherode(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn setup(name: &str) -> (PathBuf, String) {
    let d = std::env::temp_dir().join(format!("spherode-compare-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("cmp.ron");
    std::fs::write(&p, SCENE).unwrap();
    (d, p.to_str().unwrap().to_string())
}

/// `spherode compare` on the test scene with `args` (the `--vary`s and run lengths) into a
/// fresh folder named `name`; returns the output folder and `summary.csv`.
fn compare(name: &str, args: &[&str]) -> (PathBuf, String) {
    let (d, p) = setup(name);
    let out = d.join("out");
    let mut all = vec!["-q", "compare", &p];
    all.extend_from_slice(args);
    all.extend(["--out", out.to_str().unwrap()]);
    let o = spherode(&all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    (out, csv)
}

/// `spherode compare` on the test scene with `args`, which must fail; returns its stderr.
fn refusal(name: &str, args: &[&str]) -> String {
    let (_, p) = setup(name);
    let mut all = vec!["compare", &p];
    all.extend_from_slice(args);
    let o = spherode(&all);
    assert!(!o.status.success(), "{name}: {args:?} ran");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The number in column `name` of a `summary.csv` line under `header`.
fn cell(header: &str, line: &str, name: &str) -> f64 {
    let field = line.split(',').nth(column(header, name)).unwrap();
    field
        .parse()
        .unwrap_or_else(|e| panic!("{name} = {field}: {e}"))
}

/// The index of column `name` in `summary.csv`'s header line.
fn column(header: &str, name: &str) -> usize {
    header
        .split(',')
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}: {header}"))
}

#[test]
fn one_row_per_combination_with_sane_values() {
    let (out, csv) = compare(
        "rows",
        &[
            "--vary",
            "sph.neighbor_search.kind=hash_grid,sorted_grid",
            "--vary",
            "sph.kernels.pressure=spiky,cubic_spline",
            "--steps",
            "20",
            "--repeat",
            "2",
        ],
    );
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 4, "{csv}");
    let col = |name: &str| column(lines[0], name);
    for (line, label) in lines[1..].iter().zip([
        "hash_grid / spiky",
        "hash_grid / cubic_spline",
        "sorted_grid / spiky",
        "sorted_grid / cubic_spline",
    ]) {
        assert!(line.starts_with(&format!("\"{label}\",")), "{line}");
        let f: Vec<&str> = line.split(',').collect();
        let ms: f64 = f[col("ms_total")].parse().unwrap();
        let rate: f64 = f[col("particle_steps_per_s")].parse().unwrap();
        let err: f64 = f[col("density_error")].parse().unwrap();
        let steps: u64 = f[col("steps")].parse().unwrap();
        assert!(ms > 0.0 && ms.is_finite() && rate > 0.0, "{line}");
        assert!((0.0..0.5).contains(&err), "{line}");
        assert_eq!(steps, 20);
    }
    // The same kernel with a different neighbor search gives the same physics.
    let ke = col("ke_rel_diff_vs_first");
    let same_physics: f64 = lines[3].split(',').nth(ke).unwrap().parse().unwrap();
    assert!(
        same_physics.abs() < 1e-3,
        "sorted_grid/spiky vs hash_grid/spiky: {same_physics}"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("- machine: ") && report.contains("- build profile: "),
        "{report}"
    );
    for f in ["phases.png", "metric.png", "frames.png"] {
        assert!(out.join(f).metadata().unwrap().len() > 1000, "{f}");
    }
}

/// Pressure solvers side by side: each row says how many iterations per step its solve
/// took (none for WCSPH) and how compressed the fluid ended, mean and max of
/// max(ρ/ρ0 − 1, 0), in `summary.csv` and in the report's table.
#[test]
fn pressure_solvers_report_their_iterations_and_compression() {
    let (out, csv) = compare(
        "solvers",
        &[
            "--vary",
            "sph.pressure_solver.kind=wcsph,dfsph",
            "--steps",
            "10",
        ],
    );
    let lines: Vec<&str> = csv.lines().collect();
    let value = |line: &str, name: &str| cell(lines[0], line, name);
    let (wcsph, dfsph) = (lines[1], lines[2]);
    assert!(
        wcsph.starts_with("\"wcsph\",") && dfsph.starts_with("\"dfsph\","),
        "{csv}"
    );
    assert_eq!(value(wcsph, "pressure_iterations"), 0.0, "{csv}");
    assert!(value(dfsph, "pressure_iterations") >= 1.0, "{csv}");
    for line in [wcsph, dfsph] {
        let (mean, max) = (
            value(line, "compression_mean"),
            value(line, "compression_max"),
        );
        assert!((0.0..=max).contains(&mean) && max < 0.5, "{line}");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("compression mean / max") && report.contains("iterations ρ / div"),
        "{report}"
    );
}

/// `--duration`: every variant runs to the same simulated time, so an implicit solver's
/// longer steps are compared on the same work: fewer steps, with wall seconds per simulated
/// second beside ms per step, and end states taken at the same moment.
#[test]
fn a_duration_runs_every_variant_to_the_same_simulated_time() {
    let (out, csv) = compare(
        "duration",
        &[
            "--vary",
            "sph.pressure_solver.kind=wcsph,iisph",
            "--duration",
            "0.02",
            "--repeat",
            "1",
        ],
    );
    let lines: Vec<&str> = csv.lines().collect();
    let value = |line: &str, name: &str| cell(lines[0], line, name);
    let (wcsph, iisph) = (lines[1], lines[2]);
    for line in [wcsph, iisph] {
        let t = value(line, "sim_time");
        // The default step bound is 2 ms: the last step ends within one of it.
        assert!((0.02..0.0221).contains(&t), "{line}");
        let rate = value(line, "wall_s_per_sim_s");
        let ms = value(line, "ms_total");
        let steps = value(line, "steps");
        // Wall seconds per simulated second are the steps' time over the time they covered.
        let expected = ms * 1e-3 * steps / t;
        assert!(
            rate > 0.0 && (rate - expected).abs() <= 0.05 * expected,
            "{rate} against {expected}: {line}"
        );
    }
    assert!(
        value(iisph, "steps") * 5.0 < value(wcsph, "steps"),
        "the implicit solver's steps are longer: {csv}"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("- simulated time per repeat: 0.02 s") && report.contains("wall s / sim s"),
        "{report}"
    );
}

#[test]
fn a_duration_that_is_not_positive_is_refused() {
    let err = refusal(
        "badduration",
        &[
            "--vary",
            "sph.pressure_solver.kind=wcsph,dfsph",
            "--duration=0",
        ],
    );
    assert!(
        err.contains("--duration 0") && err.contains("positive"),
        "{err}"
    );
}

#[test]
fn unknown_vary_key_lists_the_valid_ones() {
    let err = refusal("badkey", &["--vary", "sph.neighbour_search.kind=a,b"]);
    assert!(
        err.contains("unknown key 'neighbour_search'") && err.contains("neighbor_search"),
        "{err}"
    );
}

#[test]
fn unknown_vary_value_lists_the_valid_ones() {
    let err = refusal(
        "badvalue",
        &["--vary", "sph.neighbor_search.kind=sorted_grid,octree"],
    );
    assert!(
        err.contains("'octree'") && err.contains("brute_force, hash_grid, sorted_grid"),
        "{err}"
    );
}

#[test]
fn samplers_compare_on_the_bunny() {
    let (d, _) = setup("samplers");
    let out = d.join("out");
    let o = spherode(&[
        "-q",
        "compare",
        "pipelines/compare_samplers.ron",
        "--vary",
        "sample.sampler.kind=cdf,alias,poisson_disk",
        "--set",
        "sample.count=5000",
        "--set",
        "render.width=64",
        "--set",
        "render.height=48",
        "--repeat",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3);
    for r in &rows {
        assert_eq!(r[1], "5000");
        let max_dist: f64 = r[5].parse().unwrap();
        assert!(max_dist < 1e-4, "points lie on the mesh: {r:?}");
    }
    let min_spacing = |r: &Vec<&str>| r[6].parse::<f64>().unwrap();
    assert!(
        min_spacing(&rows[2]) > 5.0 * min_spacing(&rows[1]),
        "blue noise spaces points out"
    );
}

#[test]
fn mixing_sample_and_solver_keys_is_refused() {
    let err = refusal(
        "mixed",
        &["--vary", "sample.count=1,2", "--vary", "sph.xsph=0,0.1"],
    );
    assert!(err.contains("separate comparisons"), "{err}");
}
