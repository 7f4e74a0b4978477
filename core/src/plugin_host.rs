//! The plugin host: loads third-party stages from shared libraries.
//!
//! A plugin is a `cdylib` built on `spherode-plugin-abi`. Loading it opens the library
//! (libloading), looks up `spherode_plugin_entry`, refuses it unless the table's ABI version
//! and size equal the host's (read before any other field), and registers every stage under
//! `<plugin>.<stage>` with [`Origin::Plugin`]. Libraries are never unloaded. Adapters make
//! the stages look like built-ins: [`ForeignKernel`], [`ForeignNeighborSearch`],
//! [`ForeignSampler`].

mod call;
mod kernel;
mod library;
mod sampler;
mod search;

pub use kernel::ForeignKernel;
pub use sampler::ForeignSampler;
pub use search::ForeignNeighborSearch;

use crate::error::Result;
use crate::registry::{KernelKind, NeighborSearchKind, Origin, Registry, SamplerKind, StageKind};
use call::{c_str, plugin_error};
use spherode_plugin_abi::{KernelVTable, NeighborSearchVTable, SamplerVTable};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A plugin that has been loaded: what it is called, where it came from, what it registered.
/// Its vtables live in the (never unloaded) library, so this can be kept or dropped freely.
#[derive(Debug, Clone)]
pub struct LoadedPlugin {
    /// The plugin's name, the prefix of its stage names.
    pub name: String,
    /// The library file, as given.
    pub path: PathBuf,
    /// The registered stages as (kind, namespaced name), e.g. `("kernel", "wendland.c2")`.
    pub stages: Vec<(&'static str, String)>,
    kernels: Vec<(String, &'static KernelVTable)>,
    searches: Vec<(String, &'static NeighborSearchVTable)>,
    samplers: Vec<(String, &'static SamplerVTable)>,
}

impl LoadedPlugin {
    /// Builds kernel `name` (namespaced, e.g. `wendland.c2`) as its concrete adapter, for
    /// callers that want its batch calls or its errors rather than a `dyn Kernel`.
    pub fn create_kernel(&self, name: &str, params: &ron::Value) -> Result<ForeignKernel> {
        let vt = self.find(&self.kernels, KernelKind::KIND, name)?;
        ForeignKernel::create(&self.path, name, vt, params)
    }

    /// Builds neighbor search `name` as its concrete adapter.
    pub fn create_neighbor_search(
        &self,
        name: &str,
        params: &ron::Value,
    ) -> Result<ForeignNeighborSearch> {
        let vt = self.find(&self.searches, NeighborSearchKind::KIND, name)?;
        ForeignNeighborSearch::create(&self.path, name, vt, params)
    }

    /// Builds sampler `name` as its concrete adapter.
    pub fn create_sampler(&self, name: &str, params: &ron::Value) -> Result<ForeignSampler> {
        let vt = self.find(&self.samplers, SamplerKind::KIND, name)?;
        ForeignSampler::create(&self.path, name, vt, params)
    }

    fn find<T>(&self, list: &[(String, &'static T)], kind: &str, name: &str) -> Result<&'static T> {
        list.iter()
            .find(|(n, _)| n == name)
            .map(|(_, vt)| *vt)
            .ok_or_else(|| {
                let known: Vec<&str> = list.iter().map(|(n, _)| n.as_str()).collect();
                plugin_error(
                    &self.path,
                    format!(
                        "no {kind} '{name}' in this plugin; it has: {}",
                        known.join(", ")
                    ),
                )
            })
    }
}

/// Loads the plugin at `path` and registers its stages in `registry`.
///
/// Every failure is an [`crate::Error::Plugin`] naming the file: missing file, not a library,
/// no entry symbol, ABI version or table size mismatch (both values stated), a malformed
/// table, or a stage name already registered. All names and summaries are read and checked
/// before anything is registered, so a refused plugin leaves the registry as it was.
pub fn load_plugin(path: &Path, registry: &mut Registry) -> Result<LoadedPlugin> {
    let checked = library::open(path)?;
    let prefix = &checked.name;
    // SAFETY (all three): names and summaries are static C strings of the checked plugin.
    let kernels = unsafe { describe(path, prefix, checked.kernels, |t| (t.name, t.summary))? };
    let searches = unsafe { describe(path, prefix, checked.searches, |t| (t.name, t.summary))? };
    let samplers = unsafe { describe(path, prefix, checked.samplers, |t| (t.name, t.summary))? };
    precheck::<KernelKind, _>(path, registry, &kernels)?;
    precheck::<NeighborSearchKind, _>(path, registry, &searches)?;
    precheck::<SamplerKind, _>(path, registry, &samplers)?;

    let plugin = Arc::new(LoadedPlugin {
        name: prefix.clone(),
        path: path.to_path_buf(),
        stages: kernels
            .iter()
            .map(|d| (KernelKind::KIND, d.name.clone()))
            .chain(
                searches
                    .iter()
                    .map(|d| (NeighborSearchKind::KIND, d.name.clone())),
            )
            .chain(samplers.iter().map(|d| (SamplerKind::KIND, d.name.clone())))
            .collect(),
        kernels: strip(&kernels),
        searches: strip(&searches),
        samplers: strip(&samplers),
    });
    let origin = || Origin::Plugin(path.to_path_buf());
    for d in &kernels {
        let (p, n) = (plugin.clone(), d.name.clone());
        registry.register::<KernelKind>(
            &d.name,
            &d.summary,
            origin(),
            Arc::new(move |params| Ok(Box::new(p.create_kernel(&n, params)?))),
        )?;
    }
    for d in &searches {
        let (p, n) = (plugin.clone(), d.name.clone());
        registry.register::<NeighborSearchKind>(
            &d.name,
            &d.summary,
            origin(),
            Arc::new(move |params| Ok(Box::new(p.create_neighbor_search(&n, params)?))),
        )?;
    }
    for d in &samplers {
        let (p, n) = (plugin.clone(), d.name.clone());
        registry.register::<SamplerKind>(
            &d.name,
            &d.summary,
            origin(),
            Arc::new(move |params| Ok(Box::new(p.create_sampler(&n, params)?))),
        )?;
    }
    Ok((*plugin).clone())
}

/// (name, table) pairs, as [`LoadedPlugin`] keeps them.
fn strip<T>(v: &[Described<T>]) -> Vec<(String, &'static T)> {
    v.iter().map(|d| (d.name.clone(), d.vt)).collect()
}

/// A stage table with its namespaced name and summary read.
struct Described<T: 'static> {
    name: String,
    summary: String,
    vt: &'static T,
}

/// Reads every table's name (as `<plugin>.<stage>`) and summary.
///
/// # Safety
/// The pointers `strings` picks must be null or NUL-terminated static strings.
unsafe fn describe<T>(
    path: &Path,
    prefix: &str,
    tables: &'static [T],
    strings: impl Fn(&T) -> (*const std::ffi::c_char, *const std::ffi::c_char),
) -> Result<Vec<Described<T>>> {
    tables
        .iter()
        .map(|vt| {
            let (name, summary) = strings(vt);
            // SAFETY: forwarded from the caller.
            unsafe {
                Ok(Described {
                    name: stage_name(path, prefix, name)?,
                    summary: c_str(path, summary, "summary")?,
                    vt,
                })
            }
        })
        .collect()
}

/// Loads every plugin in `paths`, in order, stopping at the first failure.
pub fn load_plugins<P: AsRef<Path>>(
    paths: &[P],
    registry: &mut Registry,
) -> Result<Vec<LoadedPlugin>> {
    paths
        .iter()
        .map(|p| load_plugin(p.as_ref(), registry))
        .collect()
}

/// `<plugin>.<stage>` from the stage's C name, which must be non-empty and dot-free.
///
/// # Safety
/// `p` must be null or a NUL-terminated string that outlives the call.
unsafe fn stage_name(path: &Path, prefix: &str, p: *const std::ffi::c_char) -> Result<String> {
    // SAFETY: forwarded from the caller.
    let stage = unsafe { c_str(path, p, "stage name")? };
    if stage.is_empty() || stage.contains('.') || stage.chars().any(char::is_whitespace) {
        return Err(plugin_error(
            path,
            format!("stage name '{stage}' must be non-empty, without '.' or spaces"),
        ));
    }
    Ok(format!("{prefix}.{stage}"))
}

/// Refuses the whole plugin, before registering anything, if one of its names is taken
/// (by a built-in, another plugin, or itself twice).
fn precheck<K: StageKind, T>(
    path: &Path,
    registry: &Registry,
    stages: &[Described<T>],
) -> Result<()> {
    for (i, d) in stages.iter().enumerate() {
        let name = &d.name;
        if stages[..i].iter().any(|e| &e.name == name) {
            return Err(plugin_error(
                path,
                format!("declares {} '{name}' twice", K::KIND),
            ));
        }
        if registry.contains::<K>(name) {
            let from = match registry.origin::<K>(name) {
                Some(Origin::Plugin(p)) => format!("by plugin {}", p.display()),
                _ => "as a built-in".to_string(),
            };
            return Err(plugin_error(
                path,
                format!("{} '{name}' is already registered {from}", K::KIND),
            ));
        }
    }
    Ok(())
}
