//! spherode-plugin-abi: the stable C boundary between spherode and its plugins.
//!
//! Rust's own ABI changes between compiler versions, so a plugin built with another rustc
//! than the host could not share Rust types with it. Everything that crosses is therefore a
//! `repr(C)` table ([`PluginInfo`] and one vtable per stage kind) of raw pointers, integers,
//! floats and `extern "C"` functions over caller-owned slices. The host checks
//! [`ABI_VERSION`] and the table's size before it reads anything else.
//!
//! Plugin authors do not touch the tables: they implement one safe trait per stage —
//! [`PluginKernel`], [`PluginNeighborSearch`], [`PluginSampler`], [`PluginIntegrator`],
//! [`PluginEos`], [`PluginPressureSolver`], [`PluginErosion`], [`PluginExporter`],
//! [`PluginRenderer`], [`PluginSurface`] — and call [`declare_plugin!`],
//! which generates the entry point and shims that catch panics and return status codes.
//! This crate has no dependencies, so it builds anywhere and pins nothing.

mod declare;
mod shims;
mod shims_output;
mod shims_step;
mod tables;
mod tables_output;
mod tables_step;
mod traits;
mod traits_output;
mod traits_step;
mod views;

pub use shims::{guarded, kernel_vtable, neighbor_search_vtable, sampler_vtable, write_error};
pub use shims_output::{exporter_vtable, renderer_vtable, surface_vtable};
pub use shims_step::{eos_vtable, erosion_vtable, integrator_vtable, pressure_solver_vtable};
pub use tables::*;
pub use tables_output::*;
pub use tables_step::*;
pub use traits::*;
pub use traits_output::*;
pub use traits_step::*;
pub use views::*;
