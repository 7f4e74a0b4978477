//! spherode-py: the compiled half of the `spherode` Python package (`spherode._spherode`).
//!
//! Everything here is a thin layer over the crates the CLI uses: meshes are loaded and
//! sampled by `spherode-sampling`, pipelines by `spherode-core`, runs by
//! [`spherode_run::Simulation`], images by `spherode-render`. The Python half
//! (`spherode/__init__.py`) normalises arguments and adds `compare` and `sweep`.

mod errors;
mod pipeline;
mod render;
mod sample;
mod simulation;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use spherode_core::{plugin_host, Origin, Registry};
use std::path::PathBuf;
use std::sync::{LazyLock, RwLock, RwLockReadGuard, RwLockWriteGuard};

/// The process-wide registry: built-ins plus every plugin loaded with `load_plugin` or named
/// by a pipeline, as the CLI's registry is for one command.
static REGISTRY: LazyLock<RwLock<Registry>> =
    LazyLock::new(|| RwLock::new(spherode_run::builtin_registry()));

/// Reads the registry (a poisoned lock still holds a valid registry).
pub(crate) fn registry() -> RwLockReadGuard<'static, Registry> {
    REGISTRY.read().unwrap_or_else(|e| e.into_inner())
}

/// Writes the registry (to load plugins).
pub(crate) fn registry_mut() -> RwLockWriteGuard<'static, Registry> {
    REGISTRY.write().unwrap_or_else(|e| e.into_inner())
}

/// True when some stage in `reg` came from the library at `path`.
pub(crate) fn plugin_loaded(reg: &Registry, path: &std::path::Path) -> bool {
    let want = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    reg.list().iter().any(|info| match &info.origin {
        Origin::Plugin(p) => std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()) == want,
        Origin::Builtin => false,
    })
}

/// Every registered stage as a list of dicts `{kind, name, summary, origin}`; `origin` is
/// `"builtin"` or the plugin library's path (what `spherode stages` prints).
#[pyfunction]
fn stages(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    let reg = registry();
    reg.list()
        .into_iter()
        .map(|info| {
            let d = PyDict::new(py);
            d.set_item("kind", info.kind)?;
            d.set_item("name", &info.name)?;
            d.set_item("summary", &info.summary)?;
            let origin = match &info.origin {
                Origin::Builtin => "builtin".to_string(),
                Origin::Plugin(p) => p.display().to_string(),
            };
            d.set_item("origin", origin)?;
            Ok(d)
        })
        .collect()
}

/// Loads a plugin library into the process-wide registry and returns the names of the
/// stages it registered (`<plugin>.<stage>`). Loading the same file twice is a no-op.
#[pyfunction]
fn load_plugin(path: PathBuf) -> PyResult<Vec<String>> {
    let mut reg = registry_mut();
    let before: std::collections::BTreeSet<(String, String)> = reg
        .list()
        .into_iter()
        .map(|i| (i.kind.to_string(), i.name))
        .collect();
    if !plugin_loaded(&reg, &path) {
        plugin_host::load_plugin(&path, &mut reg).map_err(errors::core)?;
    }
    Ok(reg
        .list()
        .into_iter()
        .filter(|i| match &i.origin {
            Origin::Plugin(p) => {
                !before.contains(&(i.kind.to_string(), i.name.clone()))
                    || std::fs::canonicalize(p).ok() == std::fs::canonicalize(&path).ok()
            }
            Origin::Builtin => false,
        })
        .map(|i| i.name)
        .collect())
}

/// The compiled module; `spherode/__init__.py` re-exports what users call.
#[pymodule]
fn _spherode(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SpherodeError", py.get_type::<errors::SpherodeError>())?;
    m.add("PipelineError", py.get_type::<errors::PipelineError>())?;
    m.add("BlowUp", py.get_type::<errors::BlowUp>())?;
    m.add_class::<pipeline::PyPipeline>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_function(wrap_pyfunction!(stages, m)?)?;
    m.add_function(wrap_pyfunction!(load_plugin, m)?)?;
    m.add_function(wrap_pyfunction!(sample::sample_path, m)?)?;
    m.add_function(wrap_pyfunction!(sample::sample_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(render::render_points, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::rust_loop, m)?)?;
    m.add("METRICS_HEADER", spherode_run::metrics::HEADER)?;
    Ok(())
}
