//! Helpers shared by the CLI test files (each file is its own crate and uses some of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root (where `assets/` and `pipelines/` are).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh, empty temporary folder `spherode-<suite>-<pid>-<name>`.
pub fn fresh_dir(suite: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spherode-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the built `spherode` in the folder `cwd`.
pub fn spherode_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("spherode runs")
}

/// Asserts that `o` is a clean refusal (exit 1, no panic) and returns its stderr.
pub fn refused(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "expected a refusal: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// Every name in `dir`, sorted.
pub fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A small eroding scene with one solid made of the mesh file `mesh`.
pub fn solid_pipeline(mesh: &str) -> String {
    format!(
        r#"(
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.3, 0.2, 0.1)),
        spacing: 0.01,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.05, 0.1, 0.1))],
        solids: [(mesh: {mesh:?}, scale: 0.05, translation: (0.2, 0.03, 0.05))],
    ),
    erosion: Some((model: (kind: "shear_threshold"))),
)"#
    )
}
