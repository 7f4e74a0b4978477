//! `spherode plugin new` writes a crate that builds, passes its own test and loads; a bare
//! plugin name in a pipeline is found on `SPHERODE_PLUGIN_PATH`; `spherode stages` shows a
//! plugin stage's kind, library and ABI version.

mod common;

use common::{fresh_dir, refused, spherode_in};
use std::path::Path;
use std::process::Command;

/// Runs cargo `args` on the crate in `dir`, with its own target folder `target`.
fn cargo(dir: &Path, target: &Path, args: &[&str]) {
    let cargo = option_env!("CARGO").unwrap_or("cargo");
    let out = Command::new(cargo)
        .args(args)
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo {args:?} in {} failed:\n{}",
        dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn stdout(o: &std::process::Output) -> String {
    assert!(
        o.status.success(),
        "spherode failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn a_new_integrator_plugin_builds_tests_loads_and_is_found_on_the_plugin_path() {
    let dir = fresh_dir("plugin", "new");
    let o = spherode_in(
        &dir,
        &["plugin", "new", "demo_steps", "--kind", "integrator"],
    );
    assert!(stdout(&o).contains("wrote"), "names what it wrote");
    let krate = dir.join("demo_steps");
    for f in ["Cargo.toml", "src/lib.rs"] {
        assert!(krate.join(f).is_file(), "{f} written");
    }
    // A crate of its own: the spherode-plugin-abi path dependency only, built apart.
    let target = dir.join("target");
    cargo(&krate, &target, &["test", "--quiet"]);
    cargo(&krate, &target, &["build", "--quiet"]);
    let libs = target.join("debug");
    let file = format!(
        "{}demo_steps{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    let lib = libs.join(&file);
    assert!(lib.is_file(), "{} built", lib.display());

    let listing = stdout(&spherode_in(
        &dir,
        &["--plugin", lib.to_str().unwrap(), "stages"],
    ));
    let line = listing
        .lines()
        .find(|l| l.contains("demo_steps.integrator"))
        .unwrap_or_else(|| panic!("not listed:\n{listing}"));
    assert!(
        line.contains("[integrator from plugin") && line.contains("ABI 2]"),
        "{line}"
    );

    // A pipeline naming the plugin by its bare name finds it on SPHERODE_PLUGIN_PATH.
    let pipeline = dir.join("bare.ron");
    std::fs::write(
        &pipeline,
        r#"(
    name: "bare",
    plugins: ["demo_steps"],
    scene: (domain: (min: (0.0, 0.0, 0.0), max: (0.05, 0.05, 0.05)), spacing: 0.01,
            fluid: [(min: (0.0, 0.0, 0.0), max: (0.03, 0.03, 0.03))]),
    sph: (integrator: (kind: "demo_steps.integrator")),
    run: (duration: 0.002, fps: 1000.0),
)"#,
    )
    .unwrap();
    let without = spherode_in(&dir, &["validate", "bare.ron"]);
    let err = refused(&without);
    assert!(err.contains("demo_steps"), "{err}");
    let with = Command::new(env!("CARGO_BIN_EXE_spherode"))
        .args(["validate", "bare.ron"])
        .current_dir(&dir)
        .env(
            "SPHERODE_PLUGIN_PATH",
            std::env::join_paths([dir.join("nowhere"), libs.clone()]).unwrap(),
        )
        .output()
        .unwrap();
    let text = stdout(&with);
    assert!(
        text.contains(&file),
        "the resolved pipeline names the library found:\n{text}"
    );
}

#[test]
fn plugin_new_refuses_bad_names_unknown_kinds_and_existing_folders() {
    let dir = fresh_dir("plugin", "refusals");
    let e = refused(&spherode_in(
        &dir,
        &["plugin", "new", "my-plugin", "--kind", "eos"],
    ));
    assert!(e.contains("letters, digits and '_'"), "{e}");
    let e = refused(&spherode_in(
        &dir,
        &["plugin", "new", "p", "--kind", "teleporter"],
    ));
    assert!(
        e.contains("no template for kind 'teleporter'") && e.contains("integrator"),
        "{e}"
    );
    std::fs::create_dir(dir.join("taken")).unwrap();
    let e = refused(&spherode_in(
        &dir,
        &["plugin", "new", "taken", "--kind", "eos"],
    ));
    assert!(e.contains("exists already"), "{e}");
}
