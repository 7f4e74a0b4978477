//! Building and finding the plugin cdylibs the plugin tests load.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

/// The profile folder the test binary lives in (`<target>/<profile>/deps/<binary>`), where
/// cargo also puts the cdylibs of the same build settings.
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    exe.parent()
        .and_then(Path::parent)
        .expect("<target>/<profile>/deps/<binary>")
        .to_path_buf()
}

/// Builds the plugin crates `crates` (package names) once per test binary, with the target
/// dir and profile of the running test, and returns the profile folder holding them.
pub fn build(crates: &[&str]) -> PathBuf {
    static DONE: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());
    let mut done = DONE.lock().unwrap_or_else(|e| e.into_inner());
    let dir = profile_dir();
    let todo: Vec<&str> = crates
        .iter()
        .copied()
        .filter(|c| !done.contains(*c))
        .collect();
    if todo.is_empty() {
        return dir;
    }
    let target = dir.parent().expect("target dir");
    let profile = dir.file_name().unwrap().to_str().unwrap().to_string();
    let cargo = option_env!("CARGO").unwrap_or("cargo");
    let mut cmd = Command::new(cargo);
    cmd.current_dir(crate::workspace_root())
        .arg("build")
        .arg("--target-dir")
        .arg(target);
    match profile.as_str() {
        "debug" => {}
        "release" => {
            cmd.arg("--release");
        }
        other => {
            cmd.args(["--profile", other]);
        }
    }
    for c in &todo {
        cmd.args(["-p", c]);
    }
    let out = cmd.output().expect("run cargo build for the plugin crates");
    assert!(
        out.status.success(),
        "building the plugins failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    done.extend(todo.iter().map(|c| c.to_string()));
    dir
}

/// The library file of crate `package` (e.g. `spherode-plugin-stepper`), built first.
pub fn lib(package: &str) -> PathBuf {
    let dir = build(&[package]);
    dir.join(format!(
        "{}{}{}",
        std::env::consts::DLL_PREFIX,
        package.replace('-', "_"),
        std::env::consts::DLL_SUFFIX
    ))
}
