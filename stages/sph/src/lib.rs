//! spherode-sph: SPH on the CPU.
//!
//! Neighbor searches ([`neighbors`]), kernels ([`kernels`]), equations of state ([`eos`]),
//! integrators ([`integrators`]), the rayon solver ([`CpuSolver`]) with its forces and
//! boundaries, the world builder ([`build_world`]), and the erosion models ([`erosion`]).
//! [`SphSetup`] is a pipeline resolved once for every backend; [`register_builtin`] puts
//! every stage of this crate (the `cpu` backend included) into a registry.

pub mod backend;
pub mod bench;
pub mod eos;
pub mod erosion;
pub mod hydrostatic;
pub mod integrators;
pub mod kernels;
pub mod neighbors;
pub mod pressure;
pub mod setup;
pub mod solid_depth;
mod solver;
pub mod validation;
mod world_build;

pub use backend::{
    check_backend, cpu_start, create_solver, settle, Backend, BackendKind, CpuBackend,
};
pub use kernels::{KernelImpl, SphKernel, TabulatedKernel};
pub use setup::{expected_top_speed, SphSetup};
pub use solver::{phase_counts, CpuSolver, DFSPH_ADVICE, IISPH_ADVICE, PSI_RELAX_TIME};
pub use validation::front_position;
pub use world_build::build_world;

use spherode_core::Registry;

/// Registers the neighbor searches, kernels, equations of state, integrators and erosion
/// models of this crate.
pub fn register_builtin(reg: &mut Registry) {
    neighbors::register(reg);
    kernels::register(reg);
    eos::register(reg);
    integrators::register(reg);
    erosion::register_builtin(reg);
    backend::register(reg);
    pressure::register(reg);
}
