//! How pressure is found: a registry stage kind (`pressure_solver`). `wcsph` takes it from
//! the equation of state (weakly compressible, a time step bound by the speed of sound);
//! `dfsph` solves for it (Bender & Koschier 2015, 2017: a constant-density and a
//! divergence-free solve each step), and `iisph` too (Ihmsen et al. 2014: one
//! constant-density solve by relaxed Jacobi), so their step is bound by the flow speed only.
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
    /// Stop the constant-density solve when the mean compression max(ρ/ρ0 − 1, 0) the
    /// velocities would leave is below this. The default, 0.045 %, leaves 0.05 % measured:
    /// the solve predicts the density to first order in dt, and the density summed after
    /// the move reads a few percent of η more (0.0516 % at η = 0.05 % in the 20-layer tank).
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
    /// compresses the fluid), which saves iterations; the divergence solve, one
    /// iteration or so a step either way, always starts cold.
    pub warm_start: bool,
}

impl Default for DfsphParams {
    fn default() -> Self {
        DfsphParams {
            max_density_error: 0.00045,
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

/// Parameters of `iisph`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IisphParams {
    /// Relaxation ω of the Jacobi update (Ihmsen et al.'s 0.5): the update steps ω of the
    /// way to where the diagonal alone would put each pressure, which keeps the iteration
    /// from overshooting where neighbours push together.
    pub omega: f32,
    /// Stop when the mean error the step would leave is below this (0.0005 = 0.05 %): the
    /// compression max(ρ/ρ0 − 1, 0), and |ρ/ρ0 − 1| where the pressure is
    /// positive, so a pressure that overshoots (the fluid then expands) is not mistaken for
    /// convergence.
    pub max_density_error: f32,
    /// Iterations the solve takes at least (Ihmsen et al.'s 2).
    pub min_iterations: u32,
    /// Iterations the solve takes at most; reaching it prints one warning per run.
    pub max_iterations: u32,
    /// Start from half the last step's pressure (Ihmsen et al.). The update is projected
    /// on the signed residual, so a start that overshoots is taken back, not kept.
    pub warm_start: bool,
}

impl Default for IisphParams {
    fn default() -> Self {
        IisphParams {
            omega: 0.5,
            max_density_error: 0.0005,
            min_iterations: 2,
            max_iterations: 100,
            warm_start: true,
        }
    }
}

/// `iisph`: implicit incompressible SPH.
#[derive(Debug, Clone, Copy, Default)]
pub struct Iisph(pub IisphParams);

impl PressureSolver for Iisph {
    fn name(&self) -> &str {
        "iisph"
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

/// Registers `wcsph`, `dfsph` and `iisph` (kind `pressure_solver`), and the hook that registers the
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
    reg.builtin::<PressureSolverKind>(
        "iisph",
        "implicit incompressible SPH (Ihmsen et al. 2014), relaxed Jacobi: CFL on the flow speed",
        |p| {
            let params: IisphParams = parse_params("pressure_solver", "iisph", p)?;
            if !(params.omega > 0.0 && params.omega <= 1.0) {
                return Err(Error::Invalid(format!(
                    "pressure_solver iisph: omega must be in (0, 1], got {}",
                    params.omega
                )));
            }
            // NaN fails as well as a bound at or below zero.
            if params.max_density_error.is_nan() || params.max_density_error <= 0.0 {
                return Err(Error::Invalid(
                    "pressure_solver iisph: max_density_error must be positive".into(),
                ));
            }
            if params.max_iterations == 0 || params.min_iterations > params.max_iterations {
                return Err(Error::Invalid(
                    "pressure_solver iisph: need 1 ≤ max_iterations and min_iterations ≤ \
                     max_iterations"
                        .into(),
                ));
            }
            Ok(Box::new(Iisph(params)))
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn build(kind: &str, params: &str) -> Result<Box<dyn PressureSolver>, Error> {
        let mut reg = Registry::new();
        register(&mut reg);
        reg.create::<PressureSolverKind>(kind, &ron::from_str(params).unwrap())
    }

    #[test]
    fn iisph_is_implicit_and_refuses_a_relaxation_outside_0_to_1() {
        let s = build("iisph", "()").unwrap();
        assert!(s.implicit());
        let p = s.as_any().downcast_ref::<Iisph>().unwrap().0;
        assert_eq!(p, IisphParams::default());
        let e = build("iisph", "(omega: 1.5)").err().unwrap().to_string();
        assert!(e.contains("iisph") && e.contains("omega"), "{e}");
        let e = build("iisph", "(min_iterations: 5, max_iterations: 3)")
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("max_iterations"), "{e}");
    }
}
