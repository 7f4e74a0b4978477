//! Helpers shared by the end-to-end tests in `tests/tests/`.

pub mod plugin_libs;

use std::path::{Path, PathBuf};

/// The workspace root (where `pipelines/` and `assets/` live).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// A file under the workspace root.
pub fn root_file(rel: &str) -> PathBuf {
    workspace_root().join(rel)
}

/// True when the tests must fail rather than skip without a GPU adapter (CI sets it).
pub fn gpu_required() -> bool {
    std::env::var("SPHERODE_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

/// Decides what a GPU test does when no adapter exists: panics when one is required,
/// otherwise prints why it skips and returns `false`.
pub fn gpu_available_or_skip(test: &str, adapter_error: Option<&str>) -> bool {
    match adapter_error {
        None => true,
        Some(e) if gpu_required() => {
            panic!("{test}: SPHERODE_REQUIRE_GPU=1 but no GPU adapter: {e}")
        }
        Some(e) => {
            eprintln!("skipping {test}: no GPU adapter ({e}); install mesa-vulkan-drivers");
            false
        }
    }
}

/// A small dam break (a 0.08 × 0.16 m column of ~1,000 particles in a 0.3 m tank, fixed
/// dt 0.1 ms, symplectic Euler): the scene the GPU tests run on both backends, short enough
/// for a software adapter.
pub const SMALL_DAM: &str = r#"(
    name: "small_dam",
    seed: 5,
    scene: (
        domain: (min: (0.0, 0.0, 0.0), max: (0.3, 0.2, 0.04)),
        spacing: 0.008,
        fluid: [(min: (0.0, 0.0, 0.0), max: (0.08, 0.16, 0.04))],
    ),
    sph: (
        integrator: (kind: "symplectic_euler"),
        time_step: (adaptive: false, dt: 0.0001),
    ),
)"#;

/// A fresh, empty temporary directory for one test.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spherode-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

/// Helpers for the pixel tests in `tests/tests/render_*.rs`.
pub mod render {
    use spherode_core::registry::RendererKind;
    use spherode_core::{Error, Image, Registry, Renderer};

    /// Every renderer name, software first.
    pub const ALL: [&str; 4] = ["cpu_splat", "splat", "hq_splat", "sphere_impostor"];

    /// A registry with the built-in renderers.
    pub fn registry() -> Registry {
        let mut reg = Registry::new();
        spherode_render::register_builtin(&mut reg);
        reg
    }

    /// Renderer `name`, or `None` (after printing why) when it needs a GPU that is missing;
    /// with `SPHERODE_REQUIRE_GPU=1` a missing GPU fails the test instead.
    pub fn renderer(reg: &Registry, name: &str) -> Option<Box<dyn Renderer>> {
        match reg.create::<RendererKind>(name, &ron::Value::Unit) {
            Ok(r) => Some(r),
            Err(Error::Gpu(msg)) => {
                crate::gpu_available_or_skip(name, Some(&msg));
                None
            }
            Err(e) => panic!("creating renderer {name}: {e}"),
        }
    }

    /// Writes `img` to `$SPHERODE_TEST_IMAGES/<name>.png` when that variable is set, so a
    /// failing pixel test can be looked at.
    pub fn dump(name: &str, img: &Image) {
        if let Ok(dir) = std::env::var("SPHERODE_TEST_IMAGES") {
            let path = std::path::Path::new(&dir).join(format!("{name}.png"));
            spherode_render::write_png(&path, img).expect("write debug image");
        }
    }

    /// True when pixel (x, y) differs from the background pixel `bg`.
    pub fn covered(img: &Image, x: u32, y: u32, bg: [u8; 4]) -> bool {
        img.pixel(x, y) != bg
    }
}
