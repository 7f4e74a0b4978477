//! Opening a plugin library and checking its table before trusting it.

use super::call::{c_str, plugin_error};
use crate::error::Result;
use spherode_plugin_abi::{
    EntryFn, EosVTable, ErosionVTable, ExporterVTable, IntegratorVTable, KernelVTable,
    NeighborSearchVTable, PluginHeader, PluginInfo, PressureSolverVTable, RendererVTable,
    SamplerVTable, SurfaceVTable, ABI_VERSION, ENTRY_SYMBOL,
};
use std::path::Path;

/// A plugin's checked table: its name and its vtables, in the library's static memory, which
/// lives for the rest of the process because the library is never unloaded.
pub(crate) struct Checked {
    pub(crate) name: String,
    pub(crate) kernels: &'static [KernelVTable],
    pub(crate) searches: &'static [NeighborSearchVTable],
    pub(crate) samplers: &'static [SamplerVTable],
    pub(crate) integrators: &'static [IntegratorVTable],
    pub(crate) eos: &'static [EosVTable],
    pub(crate) pressure_solvers: &'static [PressureSolverVTable],
    pub(crate) erosion: &'static [ErosionVTable],
    pub(crate) exporters: &'static [ExporterVTable],
    pub(crate) renderers: &'static [RendererVTable],
    pub(crate) surfaces: &'static [SurfaceVTable],
}

/// A stage table: every one starts with its own size, then its name and summary.
pub(crate) trait StageTable: 'static {
    /// `struct_size` as the plugin wrote it.
    fn struct_size(&self) -> u32;
    /// The stage name and summary (static C strings of the plugin).
    fn strings(&self) -> (*const std::ffi::c_char, *const std::ffi::c_char);
}

macro_rules! sized {
    ($($t:ty),*) => {$(
        impl StageTable for $t {
            fn struct_size(&self) -> u32 {
                self.struct_size
            }
            fn strings(&self) -> (*const std::ffi::c_char, *const std::ffi::c_char) {
                (self.name, self.summary)
            }
        }
    )*};
}
sized!(
    KernelVTable,
    NeighborSearchVTable,
    SamplerVTable,
    IntegratorVTable,
    EosVTable,
    PressureSolverVTable,
    ErosionVTable,
    ExporterVTable,
    RendererVTable,
    SurfaceVTable
);

/// The `n` tables at `p`, each checked to have this host's size.
///
/// # Safety
/// For n > 0, `p` must point to `n` tables in static memory whose first field is their size.
unsafe fn checked_tables<T: StageTable>(
    path: &Path,
    p: *const T,
    n: usize,
    kind: &str,
    what: &str,
) -> Result<&'static [T]> {
    // SAFETY: forwarded from the caller.
    let tables = unsafe { table(path, p, n, kind)? };
    check_sizes(
        path,
        tables.iter().map(StageTable::struct_size),
        size_of::<T>(),
        what,
    )?;
    Ok(tables)
}

/// Opens `path`, finds the entry point, checks version and size, and reads the table.
pub(crate) fn open(path: &Path) -> Result<Checked> {
    if !path.is_file() {
        let what = if path.exists() {
            "is not a file"
        } else {
            "no such file"
        };
        return Err(plugin_error(path, what));
    }
    // What was checked is what is loaded: a name without a slash is a file in the current
    // folder (as `path.is_file()` saw it), never a search of the system's library path,
    // which `dlopen` would do for a bare name.
    let resolved = std::fs::canonicalize(path).map_err(|e| plugin_error(path, e.to_string()))?;
    // SAFETY: loading a library runs its initializers; that is the trust a user gives a
    // plugin by naming it. Nothing else of it runs before the checks below.
    let lib = unsafe { libloading::Library::new(&resolved) }
        .map_err(|e| plugin_error(path, format!("not a loadable library: {e}")))?;
    // Never unloaded: vtables, strings and handles point into it for the rest of the process,
    // and unloading Rust code that may have registered thread-local destructors is unsound.
    let lib: &'static libloading::Library = Box::leak(Box::new(lib));
    // SAFETY: the symbol's type is the ABI's entry type; a library exporting the name with
    // another type breaks the ABI contract the name stands for.
    let entry = unsafe { lib.get::<EntryFn>(ENTRY_SYMBOL.as_bytes()) }.map_err(|_| {
        plugin_error(
            path,
            format!("no entry symbol `{ENTRY_SYMBOL}` (is it a spherode plugin built with declare_plugin!?)"),
        )
    })?;
    // SAFETY: the entry point takes nothing and returns a pointer to static data.
    let info = unsafe { entry() };
    if info.is_null() {
        return Err(plugin_error(
            path,
            format!("`{ENTRY_SYMBOL}` returned null"),
        ));
    }
    // Only the two-field header is read until both fields are checked: a plugin with another
    // layout may have a shorter table.
    // SAFETY: every ABI version starts its table with this header.
    let header = unsafe { std::ptr::read(info.cast::<PluginHeader>()) };
    if header.abi_version != ABI_VERSION {
        return Err(plugin_error(
            path,
            format!(
                "ABI version mismatch: the plugin was built for ABI version {}, this spherode speaks version {ABI_VERSION}; rebuild it against this spherode-plugin-abi",
                header.abi_version
            ),
        ));
    }
    let want = size_of::<PluginInfo>();
    if header.struct_size as usize != want {
        return Err(plugin_error(
            path,
            format!(
                "PluginInfo size mismatch: the plugin's table is {} bytes, this spherode expects {want} (same ABI version, different layout: rebuild the plugin)",
                header.struct_size
            ),
        ));
    }
    // SAFETY: version and size match, so the table has this layout.
    let info: &'static PluginInfo = unsafe { &*info };
    // SAFETY: the name is a static C string of the plugin.
    let name = unsafe { c_str(path, info.name, "plugin name")? };
    if !is_plugin_name(&name) {
        return Err(plugin_error(
            path,
            format!(
                "plugin name '{name}' must be letters, digits and '_' (it prefixes stage names)"
            ),
        ));
    }
    // SAFETY (every call): the arrays are static, hold the stated number of tables, and
    // every table starts with its size, which is checked before the rest is used.
    unsafe {
        Ok(Checked {
            name,
            kernels: checked_tables(path, info.kernels, info.n_kernels, "kernel", "KernelVTable")?,
            searches: checked_tables(
                path,
                info.neighbor_searches,
                info.n_neighbor_searches,
                "neighbor_search",
                "NeighborSearchVTable",
            )?,
            samplers: checked_tables(
                path,
                info.samplers,
                info.n_samplers,
                "sampler",
                "SamplerVTable",
            )?,
            integrators: checked_tables(
                path,
                info.integrators,
                info.n_integrators,
                "integrator",
                "IntegratorVTable",
            )?,
            eos: checked_tables(
                path,
                info.equations_of_state,
                info.n_equations_of_state,
                "eos",
                "EosVTable",
            )?,
            pressure_solvers: checked_tables(
                path,
                info.pressure_solvers,
                info.n_pressure_solvers,
                "pressure_solver",
                "PressureSolverVTable",
            )?,
            erosion: checked_tables(
                path,
                info.erosion_models,
                info.n_erosion_models,
                "erosion",
                "ErosionVTable",
            )?,
            exporters: checked_tables(
                path,
                info.exporters,
                info.n_exporters,
                "exporter",
                "ExporterVTable",
            )?,
            renderers: checked_tables(
                path,
                info.renderers,
                info.n_renderers,
                "renderer",
                "RendererVTable",
            )?,
            surfaces: checked_tables(
                path,
                info.surfaces,
                info.n_surfaces,
                "surface",
                "SurfaceVTable",
            )?,
        })
    }
}

fn is_plugin_name(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// # Safety
/// For n > 0, `p` must point to `n` tables in static memory.
unsafe fn table<T>(path: &Path, p: *const T, n: usize, kind: &str) -> Result<&'static [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(plugin_error(
            path,
            format!("{n} {kind} tables announced but the array is null"),
        ));
    }
    // SAFETY: forwarded from the caller.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

fn check_sizes(
    path: &Path,
    sizes: impl Iterator<Item = u32>,
    want: usize,
    what: &str,
) -> Result<()> {
    for (i, got) in sizes.enumerate() {
        if got as usize != want {
            return Err(plugin_error(
                path,
                format!("{what} #{i} size mismatch: the plugin's is {got} bytes, this spherode expects {want}"),
            ));
        }
    }
    Ok(())
}
