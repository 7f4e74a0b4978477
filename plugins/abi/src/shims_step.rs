//! `extern "C"` shims for the in-step stages (ABI 2), each running the author's code under
//! [`guarded`] so a panic becomes [`STATUS_PANIC`].

use crate::shims::{create_with, destroy, guarded, slice, slice_mut};
use crate::tables::*;
use crate::tables_step::*;
use crate::traits_step::*;
use crate::views::{NeighborsView, ParticlesView};
use std::ffi::{c_char, c_void};

/// The borrowed particle arrays of `v`.
///
/// # Safety
/// Every pointer of `v` must be valid for `v.n` reads for `'a`.
pub(crate) unsafe fn particles_ref<'a>(v: &ParticlesView) -> ParticlesRef<'a> {
    let n = v.n;
    // SAFETY: forwarded from the caller.
    unsafe {
        ParticlesRef {
            position: slice(v.position, n),
            velocity: slice(v.velocity, n),
            acceleration: slice(v.acceleration, n),
            density: slice(v.density, n),
            pressure: slice(v.pressure, n),
            mass: slice(v.mass, n),
            phase: slice(v.phase, n),
            psi: slice(v.psi, n),
            traction: slice(v.traction, n),
            sediment: slice(v.sediment, n),
            id: slice(v.id, n),
        }
    }
}

/// The borrowed lists of `v`.
///
/// # Safety
/// `offsets` must hold `n + 1` entries and `indices` `n_indices`, valid for `'a`.
pub(crate) unsafe fn neighbors_ref<'a>(v: &NeighborsView) -> NeighborsRef<'a> {
    // SAFETY: forwarded from the caller.
    unsafe {
        NeighborsRef {
            offsets: slice(v.offsets, v.n + 1),
            indices: slice(v.indices, v.n_indices),
        }
    }
}

// ---------------------------------------------------------------- integrators

unsafe extern "C" fn integrator_create<I: PluginIntegrator>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<I>(params, err, err_len, out, I::new) }
}

unsafe extern "C" fn integrator_step<I: PluginIntegrator>(
    handle: *mut c_void,
    state: *const IntegratorStateC,
    forces: ForcesCallbackFn,
    forces_ctx: *mut c_void,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle used by one thread at a time; the state's arrays are valid for
    // the call and `forces` is the host's callback (the table's contract).
    unsafe {
        let integ = &mut *handle.cast::<I>();
        let mut step = IntegratorStep::new(*state, forces, forces_ctx);
        guarded(err, err_len, || {
            integ.step(&mut step)?;
            Ok(STATUS_OK)
        })
    }
}

/// The C table for integrator type `I`.
pub const fn integrator_vtable<I: PluginIntegrator>() -> IntegratorVTable {
    IntegratorVTable {
        struct_size: size_of::<IntegratorVTable>() as u32,
        name: I::NAME.as_ptr(),
        summary: I::SUMMARY.as_ptr(),
        create: integrator_create::<I>,
        destroy: destroy::<I>,
        step: integrator_step::<I>,
    }
}

// ---------------------------------------------------------------- equations of state

unsafe extern "C" fn eos_create<E: PluginEos>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<E>(params, err, err_len, out, E::new) }
}

unsafe extern "C" fn eos_pressure_batch<E: PluginEos>(
    handle: *const c_void,
    density: *const f32,
    n: usize,
    rest_density: f32,
    out: *mut f32,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle; `density` and `out` hold n elements each.
    unsafe {
        let e = &*handle.cast::<E>();
        let (density, out) = (slice(density, n), slice_mut(out, n));
        guarded(err, err_len, || {
            for (o, &rho) in out.iter_mut().zip(density) {
                *o = e.pressure(rho, rest_density);
            }
            Ok(STATUS_OK)
        })
    }
}

unsafe extern "C" fn eos_speed_of_sound<E: PluginEos>(
    handle: *const c_void,
    rest_density: f32,
    out: *mut f32,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle; `out` is one writable f32.
    unsafe {
        let e = &*handle.cast::<E>();
        guarded(err, err_len, || {
            *out = e.speed_of_sound(rest_density);
            Ok(STATUS_OK)
        })
    }
}

/// The C table for equation-of-state type `E`.
pub const fn eos_vtable<E: PluginEos>() -> EosVTable {
    EosVTable {
        struct_size: size_of::<EosVTable>() as u32,
        name: E::NAME.as_ptr(),
        summary: E::SUMMARY.as_ptr(),
        create: eos_create::<E>,
        destroy: destroy::<E>,
        pressure_batch: eos_pressure_batch::<E>,
        speed_of_sound: eos_speed_of_sound::<E>,
    }
}

// ---------------------------------------------------------------- pressure solvers

/// A pressure solver plus its output buffers, kept so a step allocates nothing.
struct PressureState<S> {
    solver: S,
    acceleration: Vec<[f32; 3]>,
    pressure: Vec<f32>,
}

impl<S: PluginPressureSolver> PressureState<S> {
    fn new(params: &str) -> Result<Self, String> {
        Ok(PressureState {
            solver: S::new(params)?,
            acceleration: Vec::new(),
            pressure: Vec::new(),
        })
    }
}

unsafe extern "C" fn pressure_create<S: PluginPressureSolver>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<PressureState<S>>(params, err, err_len, out, PressureState::new) }
}

unsafe extern "C" fn pressure_solve<S: PluginPressureSolver>(
    handle: *mut c_void,
    input: *const PressureInputC,
    output: *mut PressureOutputC,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle used by one thread at a time; the input's arrays hold n elements
    // (the pair arrays n_indices), the output's `capacity`.
    unsafe {
        let st = &mut *handle.cast::<PressureState<S>>();
        let (i, out) = (&*input, &mut *output);
        let n = i.n;
        let input = PressureInput {
            position: slice(i.position, n),
            velocity: slice(i.velocity, n),
            nonpressure_acceleration: slice(i.nonpressure_acceleration, n),
            density: slice(i.density, n),
            rest_density: slice(i.rest_density, n),
            mass: slice(i.mass, n),
            last_pressure: slice(i.last_pressure, n),
            phase: slice(i.phase, n),
            neighbors: neighbors_ref(&i.neighbors),
            pair_mass_grad: slice(i.pair_mass_grad, i.neighbors.n_indices),
            dt: i.dt,
            h: i.h,
            fluid_rest_density: i.fluid_rest_density,
        };
        guarded(err, err_len, || {
            st.acceleration.clear();
            st.pressure.clear();
            let stats = st
                .solver
                .solve(&input, &mut st.acceleration, &mut st.pressure)?;
            out.written_accelerations = st.acceleration.len();
            out.written_pressures = st.pressure.len();
            out.iterations = stats.iterations;
            out.residual = stats.residual;
            let na = st.acceleration.len().min(out.capacity);
            let np = st.pressure.len().min(out.capacity);
            slice_mut(out.acceleration, na).copy_from_slice(&st.acceleration[..na]);
            slice_mut(out.pressure, np).copy_from_slice(&st.pressure[..np]);
            Ok(STATUS_OK)
        })
    }
}

/// The C table for pressure-solver type `S`.
pub const fn pressure_solver_vtable<S: PluginPressureSolver>() -> PressureSolverVTable {
    PressureSolverVTable {
        struct_size: size_of::<PressureSolverVTable>() as u32,
        name: S::NAME.as_ptr(),
        summary: S::SUMMARY.as_ptr(),
        implicit: S::IMPLICIT as u32,
        create: pressure_create::<S>,
        destroy: destroy::<PressureState<S>>,
        solve: pressure_solve::<S>,
    }
}

// ---------------------------------------------------------------- erosion models

/// An erosion model plus its change list, kept between steps.
struct ErosionState<E> {
    model: E,
    changes: Vec<ErosionChange>,
}

impl<E: PluginErosion> ErosionState<E> {
    fn new(params: &str) -> Result<Self, String> {
        Ok(ErosionState {
            model: E::new(params)?,
            changes: Vec::new(),
        })
    }
}

unsafe extern "C" fn erosion_create<E: PluginErosion>(
    params: *const c_char,
    err: *mut c_char,
    err_len: usize,
    out: *mut *mut c_void,
) -> i32 {
    // SAFETY: forwarded from the host.
    unsafe { create_with::<ErosionState<E>>(params, err, err_len, out, ErosionState::new) }
}

#[allow(clippy::too_many_arguments)]
unsafe extern "C" fn erosion_update<E: PluginErosion>(
    handle: *mut c_void,
    particles: *const ParticlesView,
    neighbors: *const NeighborsView,
    ctx: *const ErosionContextC,
    changes_out: *mut ErosionChange,
    capacity: usize,
    written: *mut usize,
    err: *mut c_char,
    err_len: usize,
) -> i32 {
    // SAFETY: live handle used by one thread at a time; the views are valid for the call,
    // `changes_out` holds `capacity` entries and `written` is writable.
    unsafe {
        let st = &mut *handle.cast::<ErosionState<E>>();
        let (p, nb, ctx) = (
            particles_ref(&*particles),
            neighbors_ref(&*neighbors),
            &*ctx,
        );
        guarded(err, err_len, || {
            st.changes.clear();
            st.model.update(&p, &nb, ctx, &mut st.changes)?;
            *written = st.changes.len();
            let k = st.changes.len().min(capacity);
            slice_mut(changes_out, k).copy_from_slice(&st.changes[..k]);
            Ok(STATUS_OK)
        })
    }
}

/// The C table for erosion-model type `E`.
pub const fn erosion_vtable<E: PluginErosion>() -> ErosionVTable {
    ErosionVTable {
        struct_size: size_of::<ErosionVTable>() as u32,
        name: E::NAME.as_ptr(),
        summary: E::SUMMARY.as_ptr(),
        create: erosion_create::<E>,
        destroy: destroy::<ErosionState<E>>,
        update: erosion_update::<E>,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    /// Moves every dynamic particle by its velocity, then asks for forces once.
    struct Drift;

    impl PluginIntegrator for Drift {
        const NAME: &'static CStr = c"drift";
        const SUMMARY: &'static CStr = c"test";
        fn new(params: &str) -> Result<Self, String> {
            if params == "panic" {
                panic!("asked to")
            }
            Ok(Drift)
        }
        fn step(&mut self, step: &mut IntegratorStep<'_>) -> Result<(), String> {
            let dt = step.dt();
            let s = step.arrays();
            for i in 0..s.phase.len() {
                if crate::phase_is_dynamic(s.phase[i]) {
                    s.position[i][0] += s.velocity[i][0] * dt;
                }
            }
            step.evaluate_forces()?;
            step.evaluate_forces()
        }
    }

    unsafe extern "C" fn count(ctx: *mut c_void) -> i32 {
        // SAFETY: the tests pass a `u32` counter.
        unsafe { *ctx.cast::<u32>() += 1 };
        STATUS_OK
    }

    #[test]
    fn integrator_shim_moves_dynamic_particles_and_forwards_force_calls() {
        let vt = integrator_vtable::<Drift>();
        let mut err = [0 as c_char; 128];
        let mut handle = std::ptr::null_mut();
        // SAFETY: valid params string, error buffer and out pointer.
        let s = unsafe { (vt.create)(c"()".as_ptr(), err.as_mut_ptr(), 128, &mut handle) };
        assert_eq!(s, STATUS_OK);
        let mut pos = [[0.0f32; 3]; 2];
        let mut vel = [[1.0f32, 0.0, 0.0]; 2];
        let acc = [[0.0f32; 3]; 2];
        let phase = [crate::PHASE_FLUID, crate::PHASE_BOUNDARY];
        let state = IntegratorStateC {
            n: 2,
            position: pos.as_mut_ptr(),
            velocity: vel.as_mut_ptr(),
            acceleration: acc.as_ptr(),
            phase: phase.as_ptr(),
            dt: 0.5,
        };
        let mut calls = 0u32;
        // SAFETY: live handle; the state's arrays hold 2 elements; `count` takes the counter.
        let s = unsafe {
            (vt.step)(
                handle,
                &state,
                count,
                (&mut calls as *mut u32).cast(),
                err.as_mut_ptr(),
                128,
            )
        };
        assert_eq!((s, calls), (STATUS_OK, 2));
        assert_eq!((pos[0][0], pos[1][0]), (0.5, 0.0), "only the fluid moved");
        // SAFETY: made by this vtable's create, destroyed once.
        unsafe { (vt.destroy)(handle) };
        // A panic in `new` comes back as a status with the message, not an unwind.
        // SAFETY: as above.
        let s = unsafe { (vt.create)(c"panic".as_ptr(), err.as_mut_ptr(), 128, &mut handle) };
        assert_eq!(s, STATUS_PANIC);
        // SAFETY: the shim wrote a NUL-terminated message.
        let msg = unsafe { CStr::from_ptr(err.as_ptr()) }.to_str().unwrap();
        assert_eq!(msg, "panicked: asked to");
    }
}
