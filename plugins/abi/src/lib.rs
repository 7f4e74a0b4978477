//! spherode-plugin-abi: the stable C boundary between spherode and its plugins.
//!
//! Rust's own ABI changes between compiler versions, so a plugin built with another rustc
//! than the host could not share Rust types with it. Everything that crosses is therefore a
//! `repr(C)` table ([`PluginInfo`] and one vtable per stage kind) of raw pointers, integers,
//! floats and `extern "C"` functions over caller-owned slices. The host checks
//! [`ABI_VERSION`] and the table's size before it reads anything else.
//!
//! Plugin authors do not touch the tables: they implement [`PluginKernel`],
//! [`PluginNeighborSearch`] or [`PluginSampler`] in safe Rust and call [`declare_plugin!`],
//! which generates the entry point and shims that catch panics and return status codes.
//! This crate has no dependencies, so it builds anywhere and pins nothing.

mod declare;
mod shims;
mod tables;
mod traits;

pub use shims::{guarded, kernel_vtable, neighbor_search_vtable, sampler_vtable, write_error};
pub use tables::*;
pub use traits::*;
