use crate::neighborhoods::Neighborhoods;
use crate::world::World;

/// Facts an erosion model needs from the solver that are not in the particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErosionContext {
    /// Support radius h (m).
    pub h: f32,
    /// Particle spacing (m).
    pub spacing: f32,
    /// Fluid rest density (kg/m³).
    pub rest_density: f32,
    /// Fluid dynamic viscosity (Pa·s).
    pub viscosity: f32,
    /// Gravity (m/s²).
    pub gravity: glam::Vec3,
}

/// What one erosion update did.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ErosionStats {
    /// Mass taken off solid particles this update (kg).
    pub eroded_mass: f64,
    /// Mass put back onto the bed this update (kg).
    pub deposited_mass: f64,
    /// Solid particles that detached (became sediment).
    pub detached: usize,
    /// Sediment particles that settled (became solid).
    pub settled: usize,
}

/// Wears solid particles away under the fluid's traction, and deposits sediment.
pub trait ErosionModel: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Applies one step of erosion and deposition; must conserve total mass.
    fn update(
        &self,
        world: &mut World,
        neighbors: &Neighborhoods,
        ctx: &ErosionContext,
        dt: f32,
    ) -> ErosionStats;
}
