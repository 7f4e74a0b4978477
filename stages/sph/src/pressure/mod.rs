//! How pressure is found: a registry stage kind (`pressure_solver`). `wcsph` takes it from
//! the equation of state (weakly compressible, a time step bound by the speed of sound);
//! `dfsph` solves for it (Bender & Koschier 2015, 2017: a constant-density and a
//! divergence-free solve each step), so the step is bound by the flow speed only.
//!
//! The stage object carries the solver's parameters; the CPU solver recognizes it by type
//! and runs its own monomorphized loops, so nothing is dispatched per particle pair. A
//! plugin's solver ([`PluginPressure`]) is handed the step's arrays in one call per step.

mod plugin;

pub use plugin::PluginPressure;

use serde::Deserialize;
use spherode_core::registry::{parse_params, StageKind};
use spherode_core::{Error, Registry};

/// Pressure solvers (kind `pressure_solver`), chosen by `sph.pressure_solver`.
#[derive(Debug, Clone, Copy)]
pub struct PressureSolverKind;

impl StageKind for PressureSolverKind {
    type Object = dyn PressureSolver;
    const KIND: &'static str = "pressure_solver";
}

/// A pressure solver's identity and parameters.
pub trait PressureSolver: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Whether the time step is free of the speed of sound (an implicit solver).
    fn implicit(&self) -> bool;
    /// The concrete stage, so a backend can run its own loops for the ones it knows.
    fn as_any(&self) -> &dyn std::any::Any;
}

/// `wcsph`: pressure from the equation of state (`sph.eos`).
#[derive(Debug, Clone, Copy, Default)]
pub struct Wcsph;

impl PressureSolver for Wcsph {
    fn name(&self) -> &str {
        "wcsph"
    }
    fn implicit(&self) -> bool {
        false
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// Parameters of `dfsph`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DfsphParams {
    /// Stop the constant-density solve when the mean compression max(ρ/ρ0 − 1, 0) is below
    /// this (0.0005 = 0.05 %).
    pub max_density_error: f32,
    /// Stop the divergence solve when the mean compression rate times dt is below this.
    pub max_divergence_error: f32,
    /// Iterations the constant-density solve takes at least.
    pub min_iterations: u32,
    /// Iterations the divergence solve takes at least (SPlisHSPlasH's 1: its error is a
    /// rate, already small after the constant-density solve).
    pub min_divergence_iterations: u32,
    /// Iterations each solve takes at most; reaching it prints one warning per run.
    pub max_iterations: u32,
    /// Run the divergence-free solve (Bender & Koschier 2015); off leaves only the
    /// constant-density solve.
    pub divergence_solver: bool,
    /// Start the constant-density solve from half the last step's stiffness (where the step
    /// compresses the fluid, capped), which saves iterations; the divergence solve, one
    /// iteration or so a step either way, always starts cold.
    pub warm_start: bool,
}

impl Default for DfsphParams {
    fn default() -> Self {
        DfsphParams {
            max_density_error: 0.0005,
            max_divergence_error: 0.001,
            min_iterations: 2,
            min_divergence_iterations: 1,
            max_iterations: 100,
            divergence_solver: true,
            warm_start: true,
        }
    }
}

/// `dfsph`: divergence-free SPH.
#[derive(Debug, Clone, Copy, Default)]
pub struct Dfsph(pub DfsphParams);

impl PressureSolver for Dfsph {
    fn name(&self) -> &str {
        "dfsph"
    }
    fn implicit(&self) -> bool {
        true
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

/// Registers `wcsph` and `dfsph` (kind `pressure_solver`), and the hook that registers the
/// pressure solvers of plugins loaded later.
pub fn register(reg: &mut Registry) {
    plugin::register_hook(reg);
    reg.builtin::<PressureSolverKind>(
        "wcsph",
        "weakly compressible: pressure from the equation of state",
        |p| {
            parse_params::<NoParams>("pressure_solver", "wcsph", p)?;
            Ok(Box::new(Wcsph))
        },
    );
    reg.builtin::<PressureSolverKind>(
        "dfsph",
        "divergence-free SPH (Bender & Koschier 2015, 2017): implicit, CFL on the flow speed",
        |p| {
            let params: DfsphParams = parse_params("pressure_solver", "dfsph", p)?;
            if !(params.max_density_error > 0.0 && params.max_divergence_error > 0.0) {
                return Err(Error::Invalid(
                    "pressure_solver dfsph: the error bounds must be positive".into(),
                ));
            }
            let most = params.max_iterations;
            if most == 0 || params.min_iterations.max(params.min_divergence_iterations) > most {
                return Err(Error::Invalid(
                    "pressure_solver dfsph: need 1 ≤ max_iterations, and min_iterations and \
                     min_divergence_iterations ≤ max_iterations"
                        .into(),
                ));
            }
            Ok(Box::new(Dfsph(params)))
        },
    );
}
