//! The plugin host: loads third-party stages from shared libraries.
//!
//! A plugin is a `cdylib` built on `spherode-plugin-abi`. Loading it opens the library
//! (libloading), looks up `spherode_plugin_entry`, refuses it unless the table's ABI version
//! and size equal the host's (read before any other field), and registers every stage under
//! `<plugin>.<stage>` with [`Origin::Plugin`]. Libraries are never unloaded. Adapters make
//! the stages look like built-ins and check everything a plugin returns before the world
//! sees it: [`ForeignKernel`], [`ForeignNeighborSearch`], [`ForeignSampler`],
//! [`ForeignIntegrator`], [`ForeignEos`], [`ForeignPressureSolver`], [`ForeignErosion`],
//! [`ForeignExporter`], [`ForeignRenderer`], [`ForeignSurface`]. Kinds defined outside core
//! (pressure solvers, surfaces) are registered by [`crate::registry::PluginHook`]s that their
//! crates add to the registry.

mod call;
mod eos;
mod erosion;
mod exporter;
mod fault;
mod integrator;
mod kernel;
mod library;
mod plugin_path;
mod pressure;
mod renderer;
mod sampler;
mod search;
mod surface;
mod views;

pub use eos::ForeignEos;
pub use erosion::ForeignErosion;
pub use exporter::ForeignExporter;
pub use fault::take_stage_fault;
pub use integrator::ForeignIntegrator;
pub use kernel::ForeignKernel;
pub use plugin_path::{find_on_plugin_path, PLUGIN_PATH_VAR};
pub use pressure::{ForeignPressureSolver, PressureArrays, PressureSolveStats};
pub use renderer::ForeignRenderer;
pub use sampler::ForeignSampler;
pub use search::ForeignNeighborSearch;
/// The ABI version this host speaks (every loaded plugin's).
pub use spherode_plugin_abi::ABI_VERSION;
pub use surface::ForeignSurface;

use crate::error::Result;
use crate::registry::{
    EosKind, ErosionKind, ExporterKind, IntegratorKind, KernelKind, NeighborSearchKind, Origin,
    Registry, RendererKind, SamplerKind, StageKind,
};
use call::{c_str, plugin_error};
use library::StageTable;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The stage kinds registered by hooks rather than by core (their kind types live in other
/// crates), named as those kinds' `KIND`.
pub const PRESSURE_SOLVER_KIND: &str = "pressure_solver";
/// See [`PRESSURE_SOLVER_KIND`].
pub const SURFACE_KIND: &str = "surface";

/// One kind's tables of a plugin, with their namespaced names and summaries.
#[derive(Debug, Clone)]
struct Stages<T: 'static> {
    list: Vec<(String, String, &'static T)>,
}

impl<T: StageTable> Stages<T> {
    /// Reads every table's name (as `<plugin>.<stage>`) and summary.
    fn read(path: &Path, prefix: &str, tables: &'static [T]) -> Result<Self> {
        let list = tables
            .iter()
            .map(|vt| {
                let (name, summary) = vt.strings();
                // SAFETY: names and summaries are static C strings of the checked plugin.
                unsafe {
                    Ok((
                        stage_name(path, prefix, name)?,
                        c_str(path, summary, "summary")?,
                        vt,
                    ))
                }
            })
            .collect::<Result<_>>()?;
        Ok(Stages { list })
    }
}

/// A plugin that has been loaded: what it is called, where it came from, what it registered.
/// Its vtables live in the (never unloaded) library, so this can be kept or dropped freely.
#[derive(Debug, Clone)]
pub struct LoadedPlugin {
    /// The plugin's name, the prefix of its stage names.
    pub name: String,
    /// The library file, as given.
    pub path: PathBuf,
    /// The ABI version it was built for (always this host's: others are refused).
    pub abi_version: u32,
    /// The registered stages as (kind, namespaced name), e.g. `("kernel", "wendland.c2")`.
    pub stages: Vec<(&'static str, String)>,
    kernels: Stages<spherode_plugin_abi::KernelVTable>,
    searches: Stages<spherode_plugin_abi::NeighborSearchVTable>,
    samplers: Stages<spherode_plugin_abi::SamplerVTable>,
    integrators: Stages<spherode_plugin_abi::IntegratorVTable>,
    eos: Stages<spherode_plugin_abi::EosVTable>,
    pressure_solvers: Stages<spherode_plugin_abi::PressureSolverVTable>,
    erosion: Stages<spherode_plugin_abi::ErosionVTable>,
    exporters: Stages<spherode_plugin_abi::ExporterVTable>,
    renderers: Stages<spherode_plugin_abi::RendererVTable>,
    surfaces: Stages<spherode_plugin_abi::SurfaceVTable>,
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

    /// Builds integrator `name` as its concrete adapter.
    pub fn create_integrator(&self, name: &str, params: &ron::Value) -> Result<ForeignIntegrator> {
        let vt = self.find(&self.integrators, IntegratorKind::KIND, name)?;
        ForeignIntegrator::create(&self.path, name, vt, params)
    }

    /// Builds equation of state `name` as its concrete adapter.
    pub fn create_eos(&self, name: &str, params: &ron::Value) -> Result<ForeignEos> {
        let vt = self.find(&self.eos, EosKind::KIND, name)?;
        ForeignEos::create(&self.path, name, vt, params)
    }

    /// Builds pressure solver `name` as its concrete adapter (spherode-sph wraps it as a
    /// `pressure_solver` stage).
    pub fn create_pressure_solver(
        &self,
        name: &str,
        params: &ron::Value,
    ) -> Result<ForeignPressureSolver> {
        let vt = self.find(&self.pressure_solvers, PRESSURE_SOLVER_KIND, name)?;
        ForeignPressureSolver::create(&self.path, name, vt, params)
    }

    /// Builds erosion model `name` as its concrete adapter.
    pub fn create_erosion(&self, name: &str, params: &ron::Value) -> Result<ForeignErosion> {
        let vt = self.find(&self.erosion, ErosionKind::KIND, name)?;
        ForeignErosion::create(&self.path, name, vt, params)
    }

    /// Builds exporter `name` as its concrete adapter.
    pub fn create_exporter(&self, name: &str, params: &ron::Value) -> Result<ForeignExporter> {
        let vt = self.find(&self.exporters, ExporterKind::KIND, name)?;
        ForeignExporter::create(&self.path, name, vt, params)
    }

    /// Builds renderer `name` as its concrete adapter.
    pub fn create_renderer(&self, name: &str, params: &ron::Value) -> Result<ForeignRenderer> {
        let vt = self.find(&self.renderers, RendererKind::KIND, name)?;
        ForeignRenderer::create(&self.path, name, vt, params)
    }

    /// Builds surface reconstructor `name` as its concrete adapter (spherode-surface wraps
    /// it as a `surface` stage).
    pub fn create_surface(&self, name: &str, params: &ron::Value) -> Result<ForeignSurface> {
        let vt = self.find(&self.surfaces, SURFACE_KIND, name)?;
        ForeignSurface::create(&self.path, name, vt, params)
    }

    /// (name, summary) of every stage of kind `kind` (a `StageKind::KIND`), for the hooks
    /// that register kinds defined outside core.
    pub fn stages_of(&self, kind: &str) -> Vec<(String, String)> {
        fn names<T>(s: &Stages<T>) -> Vec<(String, String)> {
            s.list
                .iter()
                .map(|(n, d, _)| (n.clone(), d.clone()))
                .collect()
        }
        match kind {
            PRESSURE_SOLVER_KIND => names(&self.pressure_solvers),
            SURFACE_KIND => names(&self.surfaces),
            k if k == KernelKind::KIND => names(&self.kernels),
            k if k == NeighborSearchKind::KIND => names(&self.searches),
            k if k == SamplerKind::KIND => names(&self.samplers),
            k if k == IntegratorKind::KIND => names(&self.integrators),
            k if k == EosKind::KIND => names(&self.eos),
            k if k == ErosionKind::KIND => names(&self.erosion),
            k if k == ExporterKind::KIND => names(&self.exporters),
            k if k == RendererKind::KIND => names(&self.renderers),
            _ => Vec::new(),
        }
    }

    /// Where this plugin's stages say they came from.
    pub fn origin(&self) -> Origin {
        Origin::Plugin(self.path.clone())
    }

    fn find<T>(&self, s: &Stages<T>, kind: &str, name: &str) -> Result<&'static T> {
        s.list
            .iter()
            .find(|(n, _, _)| n == name)
            .map(|(_, _, vt)| *vt)
            .ok_or_else(|| {
                let known: Vec<&str> = s.list.iter().map(|(n, _, _)| n.as_str()).collect();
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
    let c = library::open(path)?;
    let prefix = &c.name;
    let mut plugin = LoadedPlugin {
        name: prefix.clone(),
        path: path.to_path_buf(),
        abi_version: ABI_VERSION,
        stages: Vec::new(),
        kernels: Stages::read(path, prefix, c.kernels)?,
        searches: Stages::read(path, prefix, c.searches)?,
        samplers: Stages::read(path, prefix, c.samplers)?,
        integrators: Stages::read(path, prefix, c.integrators)?,
        eos: Stages::read(path, prefix, c.eos)?,
        pressure_solvers: Stages::read(path, prefix, c.pressure_solvers)?,
        erosion: Stages::read(path, prefix, c.erosion)?,
        exporters: Stages::read(path, prefix, c.exporters)?,
        renderers: Stages::read(path, prefix, c.renderers)?,
        surfaces: Stages::read(path, prefix, c.surfaces)?,
    };
    let kinds: [&'static str; 10] = [
        KernelKind::KIND,
        NeighborSearchKind::KIND,
        SamplerKind::KIND,
        IntegratorKind::KIND,
        EosKind::KIND,
        PRESSURE_SOLVER_KIND,
        ErosionKind::KIND,
        ExporterKind::KIND,
        RendererKind::KIND,
        SURFACE_KIND,
    ];
    let hooked = [PRESSURE_SOLVER_KIND, SURFACE_KIND];
    for kind in kinds {
        let names = plugin.stages_of(kind);
        precheck(path, registry, kind, &names)?;
        // A kind registered by a hook is left out when this program has none for it (a bare
        // `Registry` without spherode-sph or spherode-surface): nothing would build it.
        if hooked.contains(&kind) && !registry.has_plugin_hook(kind) {
            continue;
        }
        plugin
            .stages
            .extend(names.into_iter().map(|(n, _)| (kind, n)));
    }

    let plugin = Arc::new(plugin);
    register::<KernelKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_kernel(n, v)?))
    })?;
    register::<NeighborSearchKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_neighbor_search(n, v)?))
    })?;
    register::<SamplerKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_sampler(n, v)?))
    })?;
    register::<IntegratorKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_integrator(n, v)?))
    })?;
    register::<EosKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_eos(n, v)?))
    })?;
    register::<ErosionKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_erosion(n, v)?))
    })?;
    register::<ExporterKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_exporter(n, v)?))
    })?;
    register::<RendererKind>(registry, &plugin, |p, n, v| {
        Ok(Box::new(p.create_renderer(n, v)?))
    })?;
    for hook in registry.plugin_hooks() {
        hook(&plugin, registry)?;
    }
    Ok((*plugin).clone())
}

/// Builds a stage of kind `K` of a loaded plugin: (plugin, namespaced name, params).
type Make<K> = fn(&LoadedPlugin, &str, &ron::Value) -> Result<Box<<K as StageKind>::Object>>;

/// Registers every stage of kind `K` of `plugin`, each built by `make`.
fn register<K: StageKind>(
    registry: &mut Registry,
    plugin: &Arc<LoadedPlugin>,
    make: Make<K>,
) -> Result<()> {
    for (name, summary) in plugin.stages_of(K::KIND) {
        let (p, n) = (plugin.clone(), name.clone());
        registry.register::<K>(
            &name,
            &summary,
            plugin.origin(),
            Arc::new(move |params| make(&p, &n, params)),
        )?;
    }
    Ok(())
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
fn precheck(
    path: &Path,
    registry: &Registry,
    kind: &str,
    stages: &[(String, String)],
) -> Result<()> {
    for (i, (name, _)) in stages.iter().enumerate() {
        if stages[..i].iter().any(|(e, _)| e == name) {
            return Err(plugin_error(
                path,
                format!("declares {kind} '{name}' twice"),
            ));
        }
        if let Some(origin) = registry.origin_of(kind, name) {
            let from = match origin {
                Origin::Plugin(p) => format!("by plugin {}", p.display()),
                Origin::Builtin => "as a built-in".to_string(),
            };
            return Err(plugin_error(
                path,
                format!("{kind} '{name}' is already registered {from}"),
            ));
        }
    }
    Ok(())
}
