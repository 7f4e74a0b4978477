//! The tables of the stages that run inside a solver step: integrators, equations of state,
//! pressure solvers and erosion models (ABI 2). Each call covers every particle at once.

use crate::tables::{CreateFn, DestroyFn};
use crate::views::{NeighborsView, ParticlesView};
use std::ffi::{c_char, c_void};

/// The arrays an integrator moves, lent for one `step`. `position` and `velocity` are the
/// plugin's to change (for dynamic particles only); `acceleration` is rewritten by the host
/// each time the plugin calls its force callback.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct IntegratorStateC {
    /// Number of particles.
    pub n: usize,
    /// Positions (m), read-write.
    pub position: *mut [f32; 3],
    /// Velocities (m/s), read-write.
    pub velocity: *mut [f32; 3],
    /// Accelerations at the current state (m/s²), read-only.
    pub acceleration: *const [f32; 3],
    /// Phase codes; only [`crate::phase_is_dynamic`] particles may move.
    pub phase: *const u8,
    /// The time step (s).
    pub dt: f32,
}

/// The host's force evaluation: takes the positions and velocities in the state as they
/// are, recomputes every acceleration (which may also adjust positions and velocities, e.g.
/// a wall reflecting a particle) and writes them back into the state. Returns a status.
pub type ForcesCallbackFn = unsafe extern "C" fn(ctx: *mut c_void) -> i32;

/// A time integrator.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct IntegratorVTable {
    /// `size_of::<IntegratorVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Advances `state` by `state.dt`, calling `forces(forces_ctx)` as often as the scheme
    /// needs (at least once, last after the final positions are set).
    pub step: unsafe extern "C" fn(
        handle: *mut c_void,
        state: *const IntegratorStateC,
        forces: ForcesCallbackFn,
        forces_ctx: *mut c_void,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

/// An equation of state.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct EosVTable {
    /// `size_of::<EosVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Pressure (Pa) for each of `n` densities, for a fluid of `rest_density`.
    pub pressure_batch: unsafe extern "C" fn(
        handle: *const c_void,
        density: *const f32,
        n: usize,
        rest_density: f32,
        out: *mut f32,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
    /// The speed of sound (m/s) the law implies at `rest_density`, into `out`.
    pub speed_of_sound: unsafe extern "C" fn(
        handle: *const c_void,
        rest_density: f32,
        out: *mut f32,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

/// What a pressure solver is given for one step. Every per-particle pointer holds `n`
/// elements; `pair_mass_grad` is aligned with the neighbour lists.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PressureInputC {
    /// Number of particles.
    pub n: usize,
    /// Positions (m).
    pub position: *const [f32; 3],
    /// Velocities at the start of the step (m/s).
    pub velocity: *const [f32; 3],
    /// Accelerations of every force but pressure (gravity, viscosity, walls' friction…).
    pub nonpressure_acceleration: *const [f32; 3],
    /// Densities at the current positions (kg/m³).
    pub density: *const f32,
    /// Each particle's rest density (fluid ρ0, a sediment grain's own).
    pub rest_density: *const f32,
    /// Masses (kg).
    pub mass: *const f32,
    /// Last step's pressures (Pa): a warm start.
    pub last_pressure: *const f32,
    /// Phase codes; solve for dynamic particles, static ones are walls.
    pub phase: *const u8,
    /// The step's neighbourhoods (static particles' lists may be empty).
    pub neighbors: NeighborsView,
    /// For list entry k of particle i (neighbour j): m_j ∇W(x_i − x_j, h) with the density
    /// kernel, where m_j is j's mass (dynamic j) or its ψ (static j, Akinci's boundary
    /// mass); zero for j = i and for static i.
    pub pair_mass_grad: *const [f32; 3],
    /// The time step (s).
    pub dt: f32,
    /// Support radius h (m).
    pub h: f32,
    /// The fluid's rest density ρ0 (kg/m³).
    pub fluid_rest_density: f32,
}

/// Where a pressure solver writes its answer: caller-owned arrays of `capacity` (= n)
/// elements, and the counts and statistics it fills in.
#[repr(C)]
#[derive(Debug)]
pub struct PressureOutputC {
    /// Room for `capacity` pressure accelerations (m/s²).
    pub acceleration: *mut [f32; 3],
    /// Room for `capacity` pressures (Pa).
    pub pressure: *mut f32,
    /// Length of both arrays.
    pub capacity: usize,
    /// Written by the plugin: accelerations produced (must equal `n`).
    pub written_accelerations: usize,
    /// Written by the plugin: pressures produced (must equal `n`).
    pub written_pressures: usize,
    /// Written by the plugin: iterations the solve took.
    pub iterations: u32,
    /// Written by the plugin: the residual it stopped at (e.g. mean relative compression).
    pub residual: f32,
}

/// A pressure solver.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PressureSolverVTable {
    /// `size_of::<PressureSolverVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// 1 when the solver is implicit (the time step need not resolve the speed of sound).
    pub implicit: u32,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Solves for the step's pressures and their accelerations.
    pub solve: unsafe extern "C" fn(
        handle: *mut c_void,
        input: *const PressureInputC,
        output: *mut PressureOutputC,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

/// An erosion model's view of the step's constants.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ErosionContextC {
    /// Support radius h (m).
    pub h: f32,
    /// Particle spacing (m).
    pub spacing: f32,
    /// Fluid rest density (kg/m³).
    pub rest_density: f32,
    /// Fluid dynamic viscosity (Pa·s).
    pub viscosity: f32,
    /// Gravity (m/s²).
    pub gravity: [f32; 3],
    /// The step just taken (s).
    pub dt: f32,
}

/// [`ErosionChange::kind`]: solid `particle` spends `amount` kg of its erodible mass (its
/// `sediment`); its mass is unchanged. `amount` must be positive and at most what is left.
pub const EROSION_WEAR: u32 = 0;
/// Solid `particle` detaches whole and becomes sediment (ψ, velocity, rest time reset).
/// `amount` must be 0.
pub const EROSION_DETACH: u32 = 1;
/// Solid `particle` gives `amount` kg (of its erodible mass, less than its mass) to fluid
/// neighbour `other` as suspended sediment: mass moves, the total stays.
pub const EROSION_SUSPEND: u32 = 2;
/// Sediment `particle` settles and becomes solid again (at rest, no erodible mass left).
/// `amount` must be 0.
pub const EROSION_DEPOSIT: u32 = 3;

/// One change an erosion model asks for. The host checks every change of a step (index in
/// range, the phase the kind needs, the amount against what is there, at most one change per
/// `particle`) before it applies any, keeps the mass bookkeeping and reports the step's
/// eroded and deposited mass itself.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErosionChange {
    /// The particle changed.
    pub particle: u32,
    /// One of [`EROSION_WEAR`], [`EROSION_DETACH`], [`EROSION_SUSPEND`], [`EROSION_DEPOSIT`].
    pub kind: u32,
    /// The receiving fluid particle of [`EROSION_SUSPEND`] (ignored otherwise).
    pub other: u32,
    /// Mass (kg) for [`EROSION_WEAR`] and [`EROSION_SUSPEND`]; 0 otherwise.
    pub amount: f32,
}

/// An erosion model.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ErosionVTable {
    /// `size_of::<ErosionVTable>()` as the plugin was compiled.
    pub struct_size: u32,
    /// Stage name within the plugin (NUL-terminated).
    pub name: *const c_char,
    /// One-line description (NUL-terminated).
    pub summary: *const c_char,
    /// See [`CreateFn`].
    pub create: CreateFn,
    /// See [`DestroyFn`].
    pub destroy: DestroyFn,
    /// Looks at the step's particles and writes its changes into `changes_out` (room for
    /// `capacity` = n); `written` gets their count (more than `capacity` is refused).
    pub update: unsafe extern "C" fn(
        handle: *mut c_void,
        particles: *const ParticlesView,
        neighbors: *const NeighborsView,
        ctx: *const ErosionContextC,
        changes_out: *mut ErosionChange,
        capacity: usize,
        written: *mut usize,
        err_buf: *mut c_char,
        err_len: usize,
    ) -> i32,
}

// SAFETY: vtables hold only function pointers, integers and pointers to static C strings.
unsafe impl Sync for IntegratorVTable {}
unsafe impl Send for IntegratorVTable {}
unsafe impl Sync for EosVTable {}
unsafe impl Send for EosVTable {}
unsafe impl Sync for PressureSolverVTable {}
unsafe impl Send for PressureSolverVTable {}
unsafe impl Sync for ErosionVTable {}
unsafe impl Send for ErosionVTable {}
