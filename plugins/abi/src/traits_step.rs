//! The safe traits of the in-step stages (ABI 2): integrators, equations of state, pressure
//! solvers, erosion models, and the borrowed views they are handed.

use crate::tables::STATUS_OK;
use crate::tables_step::{ErosionChange, ErosionContextC, ForcesCallbackFn, IntegratorStateC};
use std::ffi::{c_void, CStr};
use std::marker::PhantomData;

/// The particle arrays, borrowed for one call (every slice has the same length).
#[derive(Debug, Clone, Copy)]
pub struct ParticlesRef<'a> {
    /// Positions (m).
    pub position: &'a [[f32; 3]],
    /// Velocities (m/s).
    pub velocity: &'a [[f32; 3]],
    /// Accelerations of the last force evaluation (m/s²).
    pub acceleration: &'a [[f32; 3]],
    /// Densities (kg/m³).
    pub density: &'a [f32],
    /// Pressures (Pa).
    pub pressure: &'a [f32],
    /// Masses (kg).
    pub mass: &'a [f32],
    /// Phase codes ([`crate::PHASE_FLUID`] …).
    pub phase: &'a [u8],
    /// Boundary volume weight ψ of static particles.
    pub psi: &'a [f32],
    /// Force the fluid exerted on each static particle in the last step (N).
    pub traction: &'a [[f32; 3]],
    /// Per phase: erodible mass left (solid), carried sediment (fluid), rest time (sediment).
    pub sediment: &'a [f32],
    /// Stable ids.
    pub id: &'a [u32],
}

impl ParticlesRef<'_> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// CSR neighbourhoods, borrowed for one call.
#[derive(Debug, Clone, Copy)]
pub struct NeighborsRef<'a> {
    /// `n + 1` list starts.
    pub offsets: &'a [u32],
    /// Neighbour indices.
    pub indices: &'a [u32],
}

impl<'a> NeighborsRef<'a> {
    /// Particle `i`'s neighbours (itself included, ascending).
    pub fn of(&self, i: usize) -> &'a [u32] {
        &self.indices[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// The index range of particle `i`'s list in `indices` (and in arrays aligned with it).
    pub fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.offsets[i] as usize..self.offsets[i + 1] as usize
    }
}

/// The arrays of an integrator step, borrowed from [`IntegratorStep::arrays`].
#[derive(Debug)]
pub struct StepArrays<'s> {
    /// Positions (m); change only dynamic particles'.
    pub position: &'s mut [[f32; 3]],
    /// Velocities (m/s); change only dynamic particles'.
    pub velocity: &'s mut [[f32; 3]],
    /// Accelerations at the current state (m/s²).
    pub acceleration: &'s [[f32; 3]],
    /// Phase codes ([`crate::phase_is_dynamic`] says who moves).
    pub phase: &'s [u8],
}

/// One integrator step: the state, and the host's force evaluation.
///
/// The arrays are only reachable through [`Self::arrays`], which borrows the step, so no
/// slice is alive while [`Self::evaluate_forces`] lets the host rewrite them.
#[derive(Debug)]
pub struct IntegratorStep<'a> {
    state: IntegratorStateC,
    forces: ForcesCallbackFn,
    ctx: *mut c_void,
    evaluations: u32,
    _borrow: PhantomData<&'a mut ()>,
}

impl IntegratorStep<'_> {
    /// A step over `state`, calling `forces(ctx)` for force evaluations.
    ///
    /// # Safety
    /// `state`'s pointers must be valid for `state.n` elements (positions and velocities
    /// writable, unaliased) for the step's lifetime, and `forces(ctx)` must be callable.
    pub(crate) unsafe fn new(
        state: IntegratorStateC,
        forces: ForcesCallbackFn,
        ctx: *mut c_void,
    ) -> Self {
        IntegratorStep {
            state,
            forces,
            ctx,
            evaluations: 0,
            _borrow: PhantomData,
        }
    }

    /// The time step (s).
    pub fn dt(&self) -> f32 {
        self.state.dt
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.state.n
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.state.n == 0
    }

    /// How many times the forces have been evaluated in this step.
    pub fn evaluations(&self) -> u32 {
        self.evaluations
    }

    /// The state's arrays.
    pub fn arrays(&mut self) -> StepArrays<'_> {
        let n = self.state.n;
        if n == 0 {
            return StepArrays {
                position: &mut [],
                velocity: &mut [],
                acceleration: &[],
                phase: &[],
            };
        }
        // SAFETY: `new`'s contract: valid for n elements; `&mut self` makes these the only
        // live borrows.
        unsafe {
            StepArrays {
                position: std::slice::from_raw_parts_mut(self.state.position, n),
                velocity: std::slice::from_raw_parts_mut(self.state.velocity, n),
                acceleration: std::slice::from_raw_parts(self.state.acceleration, n),
                phase: std::slice::from_raw_parts(self.state.phase, n),
            }
        }
    }

    /// Asks the host to recompute the accelerations at the positions and velocities as they
    /// are now (it may adjust those too, e.g. reflect a particle at a wall).
    pub fn evaluate_forces(&mut self) -> Result<(), String> {
        self.evaluations += 1;
        // SAFETY: `new`'s contract; no slice of the state is borrowed (`&mut self`).
        match unsafe { (self.forces)(self.ctx) } {
            STATUS_OK => Ok(()),
            s => Err(format!("the host's force evaluation failed (status {s})")),
        }
    }
}

/// A time integrator. `&mut self` so it can keep scratch arrays between steps.
pub trait PluginIntegrator: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the integrator from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Advances the dynamic particles by `step.dt()`. On entry the accelerations are those
    /// of the current state; call [`IntegratorStep::evaluate_forces`] at least once, the last
    /// time at the final positions, so on return they are those of the new state.
    fn step(&mut self, step: &mut IntegratorStep<'_>) -> Result<(), String>;
}

/// An equation of state. The host calls [`Self::pressure`] once per entry of a table it
/// samples at set-up (one batch call), never per particle per step.
pub trait PluginEos: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the law from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Pressure (Pa) at `density` for a fluid of `rest_density`.
    fn pressure(&self, density: f32, rest_density: f32) -> f32;
    /// Speed of sound (m/s) at rest, for the time-step limit.
    fn speed_of_sound(&self, rest_density: f32) -> f32;
}

/// What a pressure solver is given for one step (slices over the host's arrays).
#[derive(Debug, Clone, Copy)]
pub struct PressureInput<'a> {
    /// Positions (m).
    pub position: &'a [[f32; 3]],
    /// Velocities at the start of the step (m/s).
    pub velocity: &'a [[f32; 3]],
    /// Accelerations of every force but pressure (m/s²).
    pub nonpressure_acceleration: &'a [[f32; 3]],
    /// Densities (kg/m³).
    pub density: &'a [f32],
    /// Rest density of each particle (kg/m³).
    pub rest_density: &'a [f32],
    /// Masses (kg).
    pub mass: &'a [f32],
    /// Last step's pressures (Pa), a warm start.
    pub last_pressure: &'a [f32],
    /// Phase codes.
    pub phase: &'a [u8],
    /// The neighbourhoods.
    pub neighbors: NeighborsRef<'a>,
    /// m_j ∇W_ij per list entry (ψ_j for static j; zero for j = i), see
    /// [`crate::PressureInputC::pair_mass_grad`].
    pub pair_mass_grad: &'a [[f32; 3]],
    /// The time step (s).
    pub dt: f32,
    /// Support radius (m).
    pub h: f32,
    /// Fluid rest density ρ0 (kg/m³).
    pub fluid_rest_density: f32,
}

/// What a pressure solve reports besides its arrays.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PressureStats {
    /// Iterations taken.
    pub iterations: u32,
    /// The residual it stopped at.
    pub residual: f32,
}

/// A pressure solver: pressures and pressure accelerations for the step.
pub trait PluginPressureSolver: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Whether the time step may ignore the speed of sound.
    const IMPLICIT: bool;
    /// Builds the solver from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Fills `acceleration` and `pressure` (both arrive cleared, keep their capacity) with
    /// one entry per particle (zero for static ones).
    fn solve(
        &mut self,
        input: &PressureInput<'_>,
        acceleration: &mut Vec<[f32; 3]>,
        pressure: &mut Vec<f32>,
    ) -> Result<PressureStats, String>;
}

/// An erosion model: reads the step, asks for changes; the host applies them.
pub trait PluginErosion: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the model from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Pushes this step's changes (at most one per particle) onto `changes` (arrives
    /// cleared). See [`ErosionChange`] for the kinds and the host's checks.
    fn update(
        &mut self,
        particles: &ParticlesRef<'_>,
        neighbors: &NeighborsRef<'_>,
        ctx: &ErosionContextC,
        changes: &mut Vec<ErosionChange>,
    ) -> Result<(), String>;
}
