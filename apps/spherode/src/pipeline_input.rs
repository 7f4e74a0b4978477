//! Loading a pipeline the way every subcommand needs it: file, `--set` overrides, plugins,
//! stage names and physics checked.

use anyhow::Context;
use spherode_core::pipeline::{
    apply_overrides, check_files, load_pipeline, validate_physics, validate_stages,
};
use spherode_core::{plugin_host, Origin, Pipeline, Registry};
use std::path::{Path, PathBuf};

/// Loads `path`, applies `sets`, loads the pipeline's plugins into `reg`, and validates: stage
/// names (the surface reconstructor and its params too), physics, and that every file the pipeline names (meshes) can be read, so a run
/// does not stop at a missing mesh after its set-up.
pub fn load_checked(path: &Path, sets: &[String], reg: &mut Registry) -> anyhow::Result<Pipeline> {
    let base = load_pipeline(path)?;
    let p = apply_overrides(&base, sets)?;
    load_pipeline_plugins(&p.plugins, reg)?;
    validate_stages(&p, reg).with_context(|| format!("{}", path.display()))?;
    spherode_surface::check_pipeline(&p, reg).with_context(|| format!("{}", path.display()))?;
    validate_physics(&p).with_context(|| format!("{}", path.display()))?;
    check_files(&p).with_context(|| format!("{}", path.display()))?;
    if !crate::sample_pipeline::is_sample_only(&p) {
        check_solver(&p, reg).with_context(|| format!("{}", path.display()))?;
    }
    Ok(p)
}

/// Resolves the SPH set-up the way a run will (every solver stage with its params, the
/// pressure solver and the backend included) and asks the backend whether it honours it, so
/// `validate` refuses what the run would refuse, before any set-up time is spent.
fn check_solver(p: &Pipeline, reg: &Registry) -> anyhow::Result<()> {
    let setup = spherode_sph::SphSetup::resolve(p, reg)?;
    spherode_sph::check_backend(&setup, reg)?;
    Ok(())
}

/// Loads the plugins a pipeline names that are not loaded yet.
pub fn load_pipeline_plugins(paths: &[PathBuf], reg: &mut Registry) -> anyhow::Result<()> {
    for path in paths {
        if !is_loaded(reg, path) {
            plugin_host::load_plugin(path, reg)?;
        }
    }
    Ok(())
}

/// True when some stage in `reg` came from the library at `path` (already loaded by
/// `--plugin`, say), so loading it again would only clash on names.
fn is_loaded(reg: &Registry, path: &Path) -> bool {
    let want = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    reg.list().iter().any(|info| match &info.origin {
        Origin::Plugin(p) => std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()) == want,
        Origin::Builtin => false,
    })
}
