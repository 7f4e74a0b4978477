//! Pressure solvers from plugins: the host's adapter ([`ForeignPressureSolver`]) as a
//! `pressure_solver` stage, registered by a registry hook when a plugin is loaded (core
//! cannot name this crate's kind).

use super::{PressureSolver, PressureSolverKind};
use spherode_core::plugin_host::{ForeignPressureSolver, LoadedPlugin, PRESSURE_SOLVER_KIND};
use spherode_core::{Registry, Result};
use std::sync::{Arc, Mutex, MutexGuard};

/// A plugin's pressure solver; the CPU solver recognizes it by type and hands it the step's
/// arrays once per step (`solver/plugin_pressure.rs`).
pub struct PluginPressure {
    name: String,
    implicit: bool,
    solver: Mutex<ForeignPressureSolver>,
}

impl PluginPressure {
    /// The adapter, for one solve at a time.
    pub fn lock(&self) -> MutexGuard<'_, ForeignPressureSolver> {
        self.solver.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl PressureSolver for PluginPressure {
    fn name(&self) -> &str {
        &self.name
    }
    fn implicit(&self) -> bool {
        self.implicit
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// Registers `plugin`'s pressure solvers under [`PressureSolverKind`].
fn register_plugin_stages(plugin: &LoadedPlugin, reg: &mut Registry) -> Result<()> {
    for (name, summary) in plugin.stages_of(PRESSURE_SOLVER_KIND) {
        let (p, n) = (plugin.clone(), name.clone());
        reg.register::<PressureSolverKind>(
            &name,
            &summary,
            plugin.origin(),
            Arc::new(move |params| {
                let solver = p.create_pressure_solver(&n, params)?;
                Ok(Box::new(PluginPressure {
                    name: n.clone(),
                    implicit: solver.implicit(),
                    solver: Mutex::new(solver),
                }))
            }),
        )?;
    }
    Ok(())
}

/// Adds the hook that registers plugin pressure solvers.
pub fn register_hook(reg: &mut Registry) {
    reg.add_plugin_hook(PRESSURE_SOLVER_KIND, Arc::new(register_plugin_stages));
}
