//! Example plugin `iisph`: implicit incompressible SPH (Ihmsen et al. 2014) as a pressure
//! solver, `iisph.jacobi`. The host lends the step's arrays and lists with the per-pair
//! m_j ∇W_ij of its density kernel; the plugin returns pressures and pressure accelerations
//! and the host integrates (symplectic Euler). See [`solve`] for the equations.

pub mod solve;

use serde::Deserialize;
use spherode_plugin_abi::{declare_plugin, PluginPressureSolver, PressureInput, PressureStats};
use std::ffi::CStr;

/// Parameters of `iisph.jacobi`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Relaxation ω (0.5 in the paper).
    pub omega: f32,
    /// Stop when the mean compression max(ρ/ρ0 − 1, 0) is below this (0.001 = 0.1 %).
    pub max_density_error: f32,
    /// Iterations at least.
    pub min_iterations: u32,
    /// Iterations at most.
    pub max_iterations: u32,
    /// Share of the last step's pressure each solve starts from.
    pub warm_start: f32,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            omega: 0.5,
            max_density_error: 0.001,
            min_iterations: 2,
            max_iterations: 100,
            warm_start: 0.5,
        }
    }
}

/// The solver with its scratch arrays.
pub struct Iisph {
    settings: solve::Settings,
    scratch: solve::Scratch,
}

impl PluginPressureSolver for Iisph {
    const NAME: &'static CStr = c"jacobi";
    const SUMMARY: &'static CStr =
        c"implicit incompressible SPH (Ihmsen 2014), relaxed Jacobi (plugin)";
    const IMPLICIT: bool = true;

    fn new(params: &str) -> Result<Self, String> {
        let p: Params =
            ron::from_str(params).map_err(|e| format!("iisph.jacobi: bad params: {e}"))?;
        if !(p.omega > 0.0 && p.omega <= 1.0) {
            return Err(format!(
                "iisph.jacobi: omega must be in (0, 1], got {}",
                p.omega
            ));
        }
        if p.max_density_error.is_nan() || p.max_density_error <= 0.0 || p.max_iterations == 0 {
            return Err("iisph.jacobi: need max_density_error > 0 and max_iterations ≥ 1".into());
        }
        if !(0.0..=1.0).contains(&p.warm_start) {
            return Err(format!(
                "iisph.jacobi: warm_start must be in [0, 1], got {}",
                p.warm_start
            ));
        }
        Ok(Iisph {
            settings: solve::Settings {
                omega: p.omega,
                max_density_error: p.max_density_error,
                min_iterations: p.min_iterations.min(p.max_iterations),
                max_iterations: p.max_iterations,
                warm_start: p.warm_start,
            },
            scratch: solve::Scratch::default(),
        })
    }

    fn solve(
        &mut self,
        input: &PressureInput<'_>,
        acceleration: &mut Vec<[f32; 3]>,
        pressure: &mut Vec<f32>,
    ) -> Result<PressureStats, String> {
        solve::solve(
            input,
            &self.settings,
            &mut self.scratch,
            acceleration,
            pressure,
        )
    }
}

declare_plugin! {
    name: "iisph",
    pressure_solvers: [Iisph],
}
