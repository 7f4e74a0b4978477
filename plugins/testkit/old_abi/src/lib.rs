//! Test-only: a plugin built against ABI version 1 (kernels, neighbor searches and samplers
//! only), with that version's shorter table, as a plugin compiled before ABI 2 looks. The
//! host must refuse it from the version alone, saying it was built for version 1.

use spherode_plugin_abi::{KernelVTable, NeighborSearchVTable, SamplerVTable};
use std::ffi::c_char;

/// `PluginInfo` as ABI version 1 laid it out.
#[repr(C)]
pub struct InfoV1 {
    abi_version: u32,
    struct_size: u32,
    name: *const c_char,
    kernels: *const KernelVTable,
    n_kernels: usize,
    neighbor_searches: *const NeighborSearchVTable,
    n_neighbor_searches: usize,
    samplers: *const SamplerVTable,
    n_samplers: usize,
}

// SAFETY: points only to static data.
unsafe impl Sync for InfoV1 {}

static INFO: InfoV1 = InfoV1 {
    abi_version: 1,
    struct_size: size_of::<InfoV1>() as u32,
    name: c"old_abi".as_ptr(),
    kernels: std::ptr::null(),
    n_kernels: 0,
    neighbor_searches: std::ptr::null(),
    n_neighbor_searches: 0,
    samplers: std::ptr::null(),
    n_samplers: 0,
};

/// The entry point, returning the version-1 table.
#[unsafe(no_mangle)]
pub extern "C" fn spherode_plugin_entry() -> *const InfoV1 {
    &INFO
}
