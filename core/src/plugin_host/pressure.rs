//! A plugin pressure solver: the host lends the step's arrays and lists, the plugin returns
//! pressures and pressure accelerations, which are checked before the solver uses them.

use super::call::{call, plugin_error, Handle};
use super::views::{finite3, neighbors_view, pack, phase_codes};
use crate::error::{Error, Result};
use crate::neighborhoods::Neighborhoods;
use crate::particles::Phase;
use glam::Vec3A;
use spherode_plugin_abi::{PressureInputC, PressureOutputC, PressureSolverVTable};

/// The step's arrays a pressure solve reads (every slice of the same length, `pair_mass_grad`
/// aligned with `neighbors.indices`).
#[derive(Debug, Clone, Copy)]
pub struct PressureArrays<'a> {
    /// Positions (m).
    pub position: &'a [Vec3A],
    /// Velocities at the start of the step (m/s).
    pub velocity: &'a [Vec3A],
    /// Accelerations of every force but pressure (m/s²).
    pub nonpressure_acceleration: &'a [Vec3A],
    /// Densities (kg/m³).
    pub density: &'a [f32],
    /// Each particle's rest density (kg/m³).
    pub rest_density: &'a [f32],
    /// Masses (kg).
    pub mass: &'a [f32],
    /// Last step's pressures (Pa).
    pub last_pressure: &'a [f32],
    /// Phases.
    pub phase: &'a [Phase],
    /// The lists.
    pub neighbors: &'a Neighborhoods,
    /// m_j ∇W_ij per list entry (ψ_j for static j, zero for j = i and for static i).
    pub pair_mass_grad: &'a [Vec3A],
    /// Time step (s).
    pub dt: f32,
    /// Support radius (m).
    pub h: f32,
    /// Fluid rest density (kg/m³).
    pub fluid_rest_density: f32,
}

/// What a solve reports.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PressureSolveStats {
    /// Iterations taken.
    pub iterations: u32,
    /// The residual it stopped at.
    pub residual: f32,
}

/// A pressure solver living in a plugin, with the packed copies of the arrays it is lent.
pub struct ForeignPressureSolver {
    handle: Handle,
    vt: &'static PressureSolverVTable,
    packed: [Vec<[f32; 3]>; 4],
    phase: Vec<u8>,
    acceleration: Vec<[f32; 3]>,
    pressure: Vec<f32>,
}

impl ForeignPressureSolver {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &std::path::Path,
        name: &str,
        vt: &'static PressureSolverVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignPressureSolver {
            handle,
            vt,
            packed: Default::default(),
            phase: Vec::new(),
            acceleration: Vec::new(),
            pressure: Vec::new(),
        })
    }

    /// The namespaced stage name.
    pub fn name(&self) -> &str {
        &self.handle.name
    }

    /// Whether the plugin declared itself implicit.
    pub fn implicit(&self) -> bool {
        self.vt.implicit != 0
    }

    /// One solve: writes the pressure acceleration and pressure of every dynamic particle
    /// into `acceleration` and `pressure` (static particles get zeros). Refused, with
    /// nothing written, when the plugin fails, returns another number of values than
    /// particles, or a non-finite one.
    pub fn solve(
        &mut self,
        a: &PressureArrays<'_>,
        acceleration: &mut [Vec3A],
        pressure: &mut [f32],
    ) -> Result<PressureSolveStats> {
        let n = a.position.len();
        let lens = [
            a.velocity.len(),
            a.nonpressure_acceleration.len(),
            a.density.len(),
            a.rest_density.len(),
            a.mass.len(),
            a.last_pressure.len(),
            a.phase.len(),
            acceleration.len(),
            pressure.len(),
        ];
        if lens.iter().any(|&l| l != n) || a.pair_mass_grad.len() != a.neighbors.indices.len() {
            return Err(self.bad(format!(
                "the host lent arrays of different lengths ({n} positions, {lens:?})"
            )));
        }
        let neighbors = neighbors_view(a.neighbors, n, &self.handle.path, &self.handle.name)?;
        let [pos, vel, anp, grad] = &mut self.packed;
        pack(a.position, pos);
        pack(a.velocity, vel);
        pack(a.nonpressure_acceleration, anp);
        pack(a.pair_mass_grad, grad);
        phase_codes(a.phase, &mut self.phase);
        self.acceleration.clear();
        self.acceleration.resize(n, [0.0; 3]);
        self.pressure.clear();
        self.pressure.resize(n, 0.0);
        let input = PressureInputC {
            n,
            position: pos.as_ptr(),
            velocity: vel.as_ptr(),
            nonpressure_acceleration: anp.as_ptr(),
            density: a.density.as_ptr(),
            rest_density: a.rest_density.as_ptr(),
            mass: a.mass.as_ptr(),
            last_pressure: a.last_pressure.as_ptr(),
            phase: self.phase.as_ptr(),
            neighbors,
            pair_mass_grad: grad.as_ptr(),
            dt: a.dt,
            h: a.h,
            fluid_rest_density: a.fluid_rest_density,
        };
        let mut out = PressureOutputC {
            acceleration: self.acceleration.as_mut_ptr(),
            pressure: self.pressure.as_mut_ptr(),
            capacity: n,
            written_accelerations: 0,
            written_pressures: 0,
            iterations: 0,
            residual: f32::NAN,
        };
        let f = self.vt.solve;
        let h = self.handle.ptr;
        // SAFETY: live handle used through &mut self; every input array holds n elements
        // (the pair arrays n_indices) and the outputs n, all alive for the call.
        call(
            &self.handle.path,
            &self.handle.name,
            "solve",
            |e, l| unsafe { f(h, &input, &mut out, e, l) },
        )?;
        if out.written_accelerations != n || out.written_pressures != n {
            return Err(self.bad(format!(
                "solve returned {} accelerations and {} pressures for {n} particles",
                out.written_accelerations, out.written_pressures
            )));
        }
        for i in 0..n {
            if a.phase[i].is_dynamic()
                && !(finite3(&self.acceleration[i]) && self.pressure[i].is_finite())
            {
                return Err(self.bad(format!(
                    "solve returned a non-finite value for particle {i} (acceleration {:?}, pressure {})",
                    self.acceleration[i], self.pressure[i]
                )));
            }
        }
        for i in 0..n {
            let dynamic = a.phase[i].is_dynamic();
            acceleration[i] = if dynamic {
                Vec3A::from_array(self.acceleration[i])
            } else {
                Vec3A::ZERO
            };
            pressure[i] = if dynamic { self.pressure[i] } else { 0.0 };
        }
        Ok(PressureSolveStats {
            iterations: out.iterations,
            residual: out.residual,
        })
    }

    fn bad(&self, message: String) -> Error {
        plugin_error(
            &self.handle.path,
            format!("{} (pressure_solver): {message}", self.handle.name),
        )
    }
}
