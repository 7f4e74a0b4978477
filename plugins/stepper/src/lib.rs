//! Example plugin `stepper`: time integrators over the ABI's integrator table.
//!
//! - `stepper.symplectic_euler`: v ← v + a·dt, x ← x + v·dt, then the forces at the new state
//!   (first order, symplectic; the same arithmetic as the built-in, so a run with either
//!   gives the same particles).
//! - `stepper.verlet`: textbook velocity Verlet, x ← x + v·dt + ½a·dt², forces at the new
//!   positions with the predicted velocity v + a·dt, then v ← v + ½(a + a′)·dt (second order,
//!   one force evaluation per step).
//!
//! Both move only dynamic particles (fluid and sediment) and keep their scratch in `self`.

use spherode_plugin_abi::{
    declare_plugin, params_are_default, phase_is_dynamic, IntegratorStep, PluginIntegrator,
};
use std::ffi::CStr;

/// Refuses any params: these schemes have none.
fn no_params(name: &str, params: &str) -> Result<(), String> {
    if params_are_default(params) {
        Ok(())
    } else {
        Err(format!("{name} takes no params, got `{params}`"))
    }
}

/// Semi-implicit (symplectic) Euler.
pub struct SymplecticEuler;

impl PluginIntegrator for SymplecticEuler {
    const NAME: &'static CStr = c"symplectic_euler";
    const SUMMARY: &'static CStr = c"semi-implicit Euler, first order (plugin)";

    fn new(params: &str) -> Result<Self, String> {
        no_params("stepper.symplectic_euler", params).map(|()| SymplecticEuler)
    }

    fn step(&mut self, step: &mut IntegratorStep<'_>) -> Result<(), String> {
        let dt = step.dt();
        let s = step.arrays();
        for i in 0..s.phase.len() {
            if phase_is_dynamic(s.phase[i]) {
                for k in 0..3 {
                    s.velocity[i][k] += s.acceleration[i][k] * dt;
                    s.position[i][k] += s.velocity[i][k] * dt;
                }
            }
        }
        step.evaluate_forces()
    }
}

/// Velocity Verlet; `a0` keeps the start-of-step accelerations.
pub struct Verlet {
    a0: Vec<[f32; 3]>,
}

impl PluginIntegrator for Verlet {
    const NAME: &'static CStr = c"verlet";
    const SUMMARY: &'static CStr = c"velocity Verlet, second order, one force evaluation (plugin)";

    fn new(params: &str) -> Result<Self, String> {
        no_params("stepper.verlet", params).map(|()| Verlet { a0: Vec::new() })
    }

    fn step(&mut self, step: &mut IntegratorStep<'_>) -> Result<(), String> {
        let dt = step.dt();
        {
            let s = step.arrays();
            self.a0.clear();
            self.a0.extend_from_slice(s.acceleration);
            for i in 0..s.phase.len() {
                if phase_is_dynamic(s.phase[i]) {
                    for k in 0..3 {
                        let a = s.acceleration[i][k];
                        s.position[i][k] += s.velocity[i][k] * dt + 0.5 * a * dt * dt;
                        s.velocity[i][k] += a * dt;
                    }
                }
            }
        }
        step.evaluate_forces()?;
        let s = step.arrays();
        for i in 0..s.phase.len() {
            if phase_is_dynamic(s.phase[i]) {
                for k in 0..3 {
                    // v* = v + a·dt was kicked already: add the other half of (a′ − a).
                    s.velocity[i][k] += 0.5 * (s.acceleration[i][k] - self.a0[i][k]) * dt;
                }
            }
        }
        Ok(())
    }
}

declare_plugin! {
    name: "stepper",
    integrators: [SymplecticEuler, Verlet],
}
