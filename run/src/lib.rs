//! spherode-run: one pipeline run, the same everywhere.
//!
//! `spherode run`, `spherode compare`, `spherode bench sph` and the end-to-end tests all drive
//! a [`Simulation`], so the set-up (world, solver), the frame schedule and every measurement
//! (metrics, the dam-break front against Martin & Moyce) exist once and a number printed by
//! one command means what it means in the others.

pub mod checkpoint;
pub mod dam_break;
mod error;
pub mod metrics;
mod registry;
mod simulation;
pub mod size;
mod solver;
mod world;

pub use checkpoint::Checkpoint;
pub use error::{Error, Result};
pub use metrics::Row;
pub use registry::builtin_registry;
pub use simulation::{RunEnd, Simulation};
pub use solver::create_solver;
pub use world::initial_world;
