use crate::error::Error;
use crate::particles::Particles;

/// Advances particles by one time step, calling `forces` to refresh accelerations as many
/// times as the scheme needs (once for symplectic Euler and kick–drift–kick).
///
/// On entry `acceleration` holds the forces at the current state; on return it holds the
/// forces at the new state, so schemes can reuse them.
pub trait Integrator: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Takes one step of `dt` seconds; moves only dynamic particles.
    fn step(&self, particles: &mut Particles, dt: f32, forces: &mut dyn FnMut(&mut Particles));
    /// Why the last [`Integrator::step`] was refused, if it was (a plugin integrator whose
    /// result failed the host's checks); the solver asks after every step and stops with
    /// it. Built-ins cannot fail and keep the default.
    fn take_error(&self) -> Option<Error> {
        None
    }
}
