//! A plugin integrator seen as a core [`Integrator`].

use super::call::{call, plugin_error, Handle};
use super::views::{finite3, pack, phase_codes};
use crate::error::{Error, Result};
use crate::particles::Particles;
use crate::stages::Integrator;
use glam::Vec3A;
use spherode_plugin_abi::{IntegratorStateC, IntegratorVTable, STATUS_OK, STATUS_PANIC};
use std::any::Any;
use std::ffi::c_void;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::Mutex;

/// An integrator living in a plugin.
///
/// Each step packs positions, velocities and accelerations into `[f32; 3]` arrays the plugin
/// moves, and lends it a callback that copies them into the particles, runs the host's
/// force evaluation and copies the results back: one call per step and one per force
/// evaluation, never per particle. The step is checked before the particles take it: forces
/// evaluated at least once, every dynamic position and velocity finite, no static particle
/// moved. [`Integrator::step`] cannot return an error, so a refused step leaves the
/// particles at their last force evaluation and [`Integrator::take_error`] returns why.
pub struct ForeignIntegrator {
    handle: Handle,
    vt: &'static IntegratorVTable,
    scratch: Mutex<Scratch>,
    error: Mutex<Option<Error>>,
}

/// The packed arrays of a step.
#[derive(Default)]
struct Scratch {
    position: Vec<[f32; 3]>,
    velocity: Vec<[f32; 3]>,
    acceleration: Vec<[f32; 3]>,
    phase: Vec<u8>,
}

/// What the force callback needs, behind the `ctx` pointer the plugin passes back.
struct ForcesCtx<'a> {
    particles: &'a mut Particles,
    forces: &'a mut dyn FnMut(&mut Particles),
    position: *mut [f32; 3],
    velocity: *mut [f32; 3],
    acceleration: *mut [f32; 3],
    n: usize,
    calls: u32,
    panic: Option<Box<dyn Any + Send>>,
}

/// The callback the plugin calls for a force evaluation.
///
/// # Safety
/// `ctx` is the `ForcesCtx` of the running step; the plugin holds no borrow of the packed
/// arrays while it calls (the ABI's `IntegratorStep` makes sure).
unsafe extern "C" fn forces_callback(ctx: *mut c_void) -> i32 {
    // SAFETY: see above; the packed arrays hold `n` elements each.
    let c = unsafe { &mut *ctx.cast::<ForcesCtx<'_>>() };
    c.calls += 1;
    let run = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: as above; no other reference to these arrays is alive during the call.
        let (pos, vel, acc) = unsafe {
            (
                std::slice::from_raw_parts_mut(c.position, c.n),
                std::slice::from_raw_parts_mut(c.velocity, c.n),
                std::slice::from_raw_parts_mut(c.acceleration, c.n),
            )
        };
        let p = &mut *c.particles;
        for i in 0..c.n {
            if p.phase[i].is_dynamic() {
                p.position[i] = Vec3A::from_array(pos[i]);
                p.velocity[i] = Vec3A::from_array(vel[i]);
            }
        }
        (c.forces)(p);
        for i in 0..c.n {
            pos[i] = p.position[i].to_array();
            vel[i] = p.velocity[i].to_array();
            acc[i] = p.acceleration[i].to_array();
        }
    }));
    match run {
        Ok(()) => STATUS_OK,
        Err(payload) => {
            c.panic = Some(payload);
            STATUS_PANIC
        }
    }
}

impl ForeignIntegrator {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &std::path::Path,
        name: &str,
        vt: &'static IntegratorVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignIntegrator {
            handle,
            vt,
            scratch: Mutex::new(Scratch::default()),
            error: Mutex::new(None),
        })
    }

    /// Like [`Integrator::step`], but says what went wrong.
    pub fn try_step(
        &self,
        p: &mut Particles,
        dt: f32,
        forces: &mut dyn FnMut(&mut Particles),
    ) -> Result<()> {
        let mut guard = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let s = &mut *guard;
        let n = p.len();
        pack(&p.position, &mut s.position);
        pack(&p.velocity, &mut s.velocity);
        pack(&p.acceleration, &mut s.acceleration);
        phase_codes(&p.phase, &mut s.phase);
        let state = IntegratorStateC {
            n,
            position: s.position.as_mut_ptr(),
            velocity: s.velocity.as_mut_ptr(),
            acceleration: s.acceleration.as_ptr(),
            phase: s.phase.as_ptr(),
            dt,
        };
        let mut ctx = ForcesCtx {
            particles: p,
            forces,
            position: state.position,
            velocity: state.velocity,
            acceleration: s.acceleration.as_mut_ptr(),
            n,
            calls: 0,
            panic: None,
        };
        let f = self.vt.step;
        let ctx_ptr: *mut ForcesCtx<'_> = &mut ctx;
        // SAFETY: live handle, used by one thread at a time (the scratch lock); the state's
        // arrays hold n elements and outlive the call, and `ctx` outlives it too.
        let status = call(
            &self.handle.path,
            &self.handle.name,
            "step",
            |e, l| unsafe {
                f(
                    self.handle.ptr,
                    &state,
                    forces_callback,
                    ctx_ptr.cast(),
                    e,
                    l,
                )
            },
        );
        if let Some(payload) = ctx.panic.take() {
            // The host's own force evaluation panicked: that is spherode's bug, not the
            // plugin's, so it goes on as the panic it was.
            resume_unwind(payload);
        }
        status?;
        if ctx.calls == 0 {
            return Err(self.bad("step returned without evaluating the forces".into()));
        }
        let p = ctx.particles;
        for i in 0..n {
            let (x, v) = (s.position[i], s.velocity[i]);
            if p.phase[i].is_dynamic() {
                if !(finite3(&x) && finite3(&v)) {
                    return Err(self.bad(format!(
                        "step returned a non-finite position or velocity for particle {i} ({x:?}, {v:?})"
                    )));
                }
            } else if x != p.position[i].to_array() || v != p.velocity[i].to_array() {
                return Err(self.bad(format!(
                    "step moved static particle {i} ({:?}), which only fluid and sediment may do",
                    p.phase[i]
                )));
            }
        }
        for i in 0..n {
            if p.phase[i].is_dynamic() {
                p.position[i] = Vec3A::from_array(s.position[i]);
                p.velocity[i] = Vec3A::from_array(s.velocity[i]);
            }
        }
        Ok(())
    }

    fn bad(&self, message: String) -> Error {
        plugin_error(
            &self.handle.path,
            format!("{} (integrator): {message}", self.handle.name),
        )
    }
}

impl Integrator for ForeignIntegrator {
    fn name(&self) -> &str {
        &self.handle.name
    }

    fn step(&self, p: &mut Particles, dt: f32, forces: &mut dyn FnMut(&mut Particles)) {
        if let Err(e) = self.try_step(p, dt, forces) {
            let mut slot = self.error.lock().unwrap_or_else(|e| e.into_inner());
            slot.get_or_insert(e);
        }
    }

    fn take_error(&self) -> Option<Error> {
        self.error.lock().unwrap_or_else(|e| e.into_inner()).take()
    }
}
