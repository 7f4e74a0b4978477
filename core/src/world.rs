//! The simulated world a solver advances.

use crate::aabb::Aabb;
use crate::particles::Particles;

/// Particles plus the clock; what a [`crate::Solver`] steps and a checkpoint saves.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct World {
    /// All particles, boundary included.
    pub particles: Particles,
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The time step the next step will use (s); adaptive steppers update it.
    pub dt: f32,
    /// The domain box the fluid lives in.
    pub domain: Option<Aabb>,
    /// Particle spacing (m).
    pub spacing: f32,
}
