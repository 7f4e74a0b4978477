//! The stage traits: one per kind of interchangeable algorithm.
//!
//! Every trait is object safe and `Send + Sync` so the [`crate::Registry`] can hand out boxed
//! implementations chosen by name. Hot loops never call through these objects per neighbor
//! pair: solvers monomorphize over concrete types and use the objects only at set-up.

mod eos;
mod erosion;
mod exporter;
mod integrator;
mod kernel;
mod neighbor_search;
mod renderer;
mod sampler;
mod solver;

pub use eos::EquationOfState;
pub use erosion::{ErosionContext, ErosionLaw, ErosionModel, ErosionStats};
pub use exporter::Exporter;
pub use integrator::Integrator;
pub use kernel::Kernel;
pub use neighbor_search::NeighborSearch;
pub use renderer::{Lighting, Renderer};
pub use sampler::{NormalSource, SampleReport, SampleRequest, Sampled, Sampler};
pub use solver::{PhaseTimes, Solver, StepStats};
