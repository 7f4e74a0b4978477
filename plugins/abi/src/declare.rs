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
        $(,)?
    ) => {{
        const KERNELS: &[$crate::KernelVTable] = &[$($($crate::kernel_vtable::<$k>()),*)?];
        const SEARCHES: &[$crate::NeighborSearchVTable] =
            &[$($($crate::neighbor_search_vtable::<$s>()),*)?];
        const SAMPLERS: &[$crate::SamplerVTable] = &[$($($crate::sampler_vtable::<$m>()),*)?];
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
        }
    }};
}

/// Exports a plugin: `extern "C" fn spherode_plugin_entry() -> *const PluginInfo` returning
/// a static table built from safe trait impls, with shims that catch every panic.
///
/// ```ignore
/// spherode_plugin_abi::declare_plugin! {
///     name: "wendland",
///     kernels: [WendlandC2],
/// }
/// ```
///
/// Each list (`kernels`, `neighbor_searches`, `samplers`) is optional but they must appear in
/// that order. Stages register in the host as `<name>.<stage NAME>`.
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
