//! Helpers shared by the end-to-end tests in `tests/tests/`.

use std::path::{Path, PathBuf};

/// The workspace root (where `pipelines/` and `assets/` live).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ has a parent").to_path_buf()
}

/// A file under the workspace root.
pub fn root_file(rel: &str) -> PathBuf {
    workspace_root().join(rel)
}

/// The reference data folder: `../shared/data` beside the checkout.
pub fn shared_data(rel: &str) -> PathBuf {
    workspace_root().join("../shared/data").join(rel)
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

/// A fresh, empty temporary directory for one test.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spherode-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}
