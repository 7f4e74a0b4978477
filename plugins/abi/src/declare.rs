//! The macros that turn a plugin author's trait impls into the exported C table.

/// The [`PluginInfo`](crate::PluginInfo) for a list of stage types, as a constant expression.
///
/// [`declare_plugin!`] uses it; call it directly only to build a table by hand (the test
/// plugins do, to report a wrong version on purpose).
#[macro_export]
macro_rules! plugin_info {
    (
        name: $name:literal
        $(, kernels: [$($k:ty),* $(,)?])?
        $(, neighbor_searches: [$($s:ty),* $(,)?])?
        $(, samplers: [$($m:ty),* $(,)?])?
        $(, integrators: [$($i:ty),* $(,)?])?
        $(, equations_of_state: [$($e:ty),* $(,)?])?
        $(, pressure_solvers: [$($p:ty),* $(,)?])?
        $(, erosion_models: [$($x:ty),* $(,)?])?
        $(, exporters: [$($o:ty),* $(,)?])?
        $(, renderers: [$($r:ty),* $(,)?])?
        $(, surfaces: [$($f:ty),* $(,)?])?
        $(,)?
    ) => {{
        const KERNELS: &[$crate::KernelVTable] = &[$($($crate::kernel_vtable::<$k>()),*)?];
        const SEARCHES: &[$crate::NeighborSearchVTable] =
            &[$($($crate::neighbor_search_vtable::<$s>()),*)?];
        const SAMPLERS: &[$crate::SamplerVTable] = &[$($($crate::sampler_vtable::<$m>()),*)?];
        const INTEGRATORS: &[$crate::IntegratorVTable] =
            &[$($($crate::integrator_vtable::<$i>()),*)?];
        const EOS: &[$crate::EosVTable] = &[$($($crate::eos_vtable::<$e>()),*)?];
        const PRESSURE: &[$crate::PressureSolverVTable] =
            &[$($($crate::pressure_solver_vtable::<$p>()),*)?];
        const EROSION: &[$crate::ErosionVTable] = &[$($($crate::erosion_vtable::<$x>()),*)?];
        const EXPORTERS: &[$crate::ExporterVTable] =
            &[$($($crate::exporter_vtable::<$o>()),*)?];
        const RENDERERS: &[$crate::RendererVTable] =
            &[$($($crate::renderer_vtable::<$r>()),*)?];
        const SURFACES: &[$crate::SurfaceVTable] = &[$($($crate::surface_vtable::<$f>()),*)?];
        $crate::PluginInfo {
            abi_version: $crate::ABI_VERSION,
            struct_size: ::core::mem::size_of::<$crate::PluginInfo>() as u32,
            name: ::core::concat!($name, "\0").as_ptr().cast(),
            kernels: KERNELS.as_ptr(),
            n_kernels: KERNELS.len(),
            neighbor_searches: SEARCHES.as_ptr(),
            n_neighbor_searches: SEARCHES.len(),
            samplers: SAMPLERS.as_ptr(),
            n_samplers: SAMPLERS.len(),
            integrators: INTEGRATORS.as_ptr(),
            n_integrators: INTEGRATORS.len(),
            equations_of_state: EOS.as_ptr(),
            n_equations_of_state: EOS.len(),
            pressure_solvers: PRESSURE.as_ptr(),
            n_pressure_solvers: PRESSURE.len(),
            erosion_models: EROSION.as_ptr(),
            n_erosion_models: EROSION.len(),
            exporters: EXPORTERS.as_ptr(),
            n_exporters: EXPORTERS.len(),
            renderers: RENDERERS.as_ptr(),
            n_renderers: RENDERERS.len(),
            surfaces: SURFACES.as_ptr(),
            n_surfaces: SURFACES.len(),
        }
    }};
}

/// Exports a plugin: `extern "C" fn spherode_plugin_entry() -> *const PluginInfo` returning
/// a static table built from safe trait impls, with shims that catch every panic.
///
/// ```
/// use spherode_plugin_abi::{declare_plugin, params_are_default, PluginKernel};
/// use std::ffi::CStr;
///
/// /// A (badly normalized) cone kernel, just to show the shape of a plugin.
/// struct Cone;
///
/// impl PluginKernel for Cone {
///     const NAME: &'static CStr = c"cone";
///     const SUMMARY: &'static CStr = c"W = (1 - r/h) / h^3";
///     fn new(params: &str) -> Result<Self, String> {
///         params_are_default(params).then_some(Cone).ok_or_else(|| "no params".to_string())
///     }
///     fn w(&self, r: f32, h: f32) -> f32 {
///         (1.0 - r / h).max(0.0) / (h * h * h)
///     }
///     fn grad_w(&self, r: [f32; 3], h: f32) -> [f32; 3] {
///         let len = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
///         let s = if len > 0.0 && len < h { -1.0 / (h * h * h * h * len) } else { 0.0 };
///         r.map(|x| s * x)
///     }
///     fn laplacian_w(&self, r: f32, h: f32) -> f32 {
///         if r > 0.0 && r < h { -2.0 / (h * h * h * h * r) } else { 0.0 }
///     }
/// }
///
/// declare_plugin! {
///     name: "shapes",
///     kernels: [Cone],
/// }
///
/// let info = unsafe { &*spherode_plugin_entry() };
/// assert_eq!((info.abi_version, info.n_kernels), (spherode_plugin_abi::ABI_VERSION, 1));
/// ```
///
/// Each list is optional but they must appear in this order: `kernels`, `neighbor_searches`,
/// `samplers`, `integrators`, `equations_of_state`, `pressure_solvers`, `erosion_models`,
/// `exporters`, `renderers`, `surfaces`. Stages register in the host as
/// `<name>.<stage NAME>`.
#[macro_export]
macro_rules! declare_plugin {
    ($($body:tt)*) => {
        /// The plugin's entry point, looked up by the spherode host.
        #[unsafe(no_mangle)]
        pub extern "C" fn spherode_plugin_entry() -> *const $crate::PluginInfo {
            static INFO: $crate::PluginInfo = $crate::plugin_info!($($body)*);
            &INFO
        }
    };
}
