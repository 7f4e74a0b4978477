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
    pub fn create_neighbor_search(&self, name: &str, params: &ron::Value) -> Result<ForeignNeighborSearch> {
        let vt = self.find(&self.searches, NeighborSearchKind::KIND, name)?;
        ForeignNeighborSearch::create(&self.path, name, vt, params)
    }

    /// Builds sampler `name` as its concrete adapter.
    pub fn create_sampler(&self, name: &str, params: &ron::Value) -> Result<ForeignSampler> {
        let vt = self.find(&self.samplers, SamplerKind::KIND, name)?;
        ForeignSampler::create(&self.path, name, vt, params)
    }

    fn find<T>(&self, list: &[(String, &'static T)], kind: &str, name: &str) -> Result<&'static T> {
        list.iter().find(|(n, _)| n == name).map(|(_, vt)| *vt).ok_or_else(|| {
            let known: Vec<&str> = list.iter().map(|(n, _)| n.as_str()).collect();
            plugin_error(&self.path, format!("no {kind} '{name}' in this plugin; it has: {}", known.join(", ")))
        })
    }
}

/// Loads the plugin at `path` and registers its stages in `registry`.
///
/// Every failure is an [`crate::Error::Plugin`] naming the file: missing file, not a library,
/// no entry symbol, ABI version or table size mismatch (both values stated), a malformed
/// table, or a stage name already registered (nothing is registered then).
pub fn load_plugin(path: &Path, registry: &mut Registry) -> Result<LoadedPlugin> {
    let checked = library::open(path)?;
    let prefix = &checked.name;
    let mut plugin = LoadedPlugin {
        name: prefix.clone(),
        path: path.to_path_buf(),
        stages: Vec::new(),
        kernels: Vec::new(),
        searches: Vec::new(),
        samplers: Vec::new(),
    };
    // SAFETY (all three): stage names and summaries are static C strings of the plugin.
    for vt in checked.kernels {
        let name = unsafe { stage_name(path, prefix, vt.name)? };
        plugin.kernels.push((name, vt));
    }
    for vt in checked.searches {
        let name = unsafe { stage_name(path, prefix, vt.name)? };
        plugin.searches.push((name, vt));
    }
    for vt in checked.samplers {
        let name = unsafe { stage_name(path, prefix, vt.name)? };
        plugin.samplers.push((name, vt));
    }
    precheck::<KernelKind>(path, registry, &plugin.kernels)?;
    precheck::<NeighborSearchKind>(path, registry, &plugin.searches)?;
    precheck::<SamplerKind>(path, registry, &plugin.samplers)?;

    let shared = Arc::new(plugin.clone());
    for (name, vt) in &plugin.kernels {
        let (p, n) = (shared.clone(), name.clone());
        // SAFETY: static C string of the plugin.
        let summary = unsafe { c_str(path, vt.summary, "summary")? };
        registry.register::<KernelKind>(
            name,
            &summary,
            Origin::Plugin(path.to_path_buf()),
            Arc::new(move |params| Ok(Box::new(p.create_kernel(&n, params)?))),
        )?;
        plugin.stages.push((KernelKind::KIND, name.clone()));
    }
    for (name, vt) in &plugin.searches {
        let (p, n) = (shared.clone(), name.clone());
        // SAFETY: static C string of the plugin.
        let summary = unsafe { c_str(path, vt.summary, "summary")? };
        registry.register::<NeighborSearchKind>(
            name,
            &summary,
            Origin::Plugin(path.to_path_buf()),
            Arc::new(move |params| Ok(Box::new(p.create_neighbor_search(&n, params)?))),
        )?;
        plugin.stages.push((NeighborSearchKind::KIND, name.clone()));
    }
    for (name, vt) in &plugin.samplers {
        let (p, n) = (shared.clone(), name.clone());
        // SAFETY: static C string of the plugin.
        let summary = unsafe { c_str(path, vt.summary, "summary")? };
        registry.register::<SamplerKind>(
            name,
            &summary,
            Origin::Plugin(path.to_path_buf()),
            Arc::new(move |params| Ok(Box::new(p.create_sampler(&n, params)?))),
        )?;
        plugin.stages.push((SamplerKind::KIND, name.clone()));
    }
    Ok(plugin)
}

/// Loads every plugin in `paths`, in order, stopping at the first failure.
pub fn load_plugins<P: AsRef<Path>>(paths: &[P], registry: &mut Registry) -> Result<Vec<LoadedPlugin>> {
    paths.iter().map(|p| load_plugin(p.as_ref(), registry)).collect()
}

/// `<plugin>.<stage>` from the stage's C name, which must be non-empty and dot-free.
///
/// # Safety
/// `p` must be null or a NUL-terminated string that outlives the call.
unsafe fn stage_name(path: &Path, prefix: &str, p: *const std::ffi::c_char) -> Result<String> {
    // SAFETY: forwarded from the caller.
    let stage = unsafe { c_str(path, p, "stage name")? };
    if stage.is_empty() || stage.contains('.') || stage.chars().any(char::is_whitespace) {
        return Err(plugin_error(path, format!("stage name '{stage}' must be non-empty, without '.' or spaces")));
    }
    Ok(format!("{prefix}.{stage}"))
}

/// Refuses the whole plugin, before registering anything, if one of its names is taken
/// (by a built-in, another plugin, or itself twice).
fn precheck<K: StageKind>(path: &Path, registry: &Registry, names: &[(String, &'static impl Sized)]) -> Result<()> {
    for (i, (name, _)) in names.iter().enumerate() {
        if names[..i].iter().any(|(n, _)| n == name) {
            return Err(plugin_error(path, format!("declares {} '{name}' twice", K::KIND)));
        }
        if registry.contains::<K>(name) {
            let from = match registry.origin::<K>(name) {
                Some(Origin::Plugin(p)) => format!("by plugin {}", p.display()),
                _ => "as a built-in".to_string(),
            };
            return Err(plugin_error(path, format!("{} '{name}' is already registered {from}", K::KIND)));
        }
    }
    Ok(())
}
