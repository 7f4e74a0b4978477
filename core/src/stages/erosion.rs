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
    /// Hands the model the pipeline's erosion law; models that erode by a law keep it and
    /// return true, others (a plugin with its own law) return false and the law is unused.
    fn set_law(&mut self, _law: std::sync::Arc<dyn ErosionLaw>) -> bool {
        false
    }
    /// The model as `Any`, for a backend that runs it on its own device (the wgpu solver
    /// recognises the built-in models and reads their parameters); `None` for a model that
    /// only runs on the host, which such a backend then refuses by name.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
}

/// How fast a bed under shear stress wears: the law a hydraulic engineer would name
/// (Partheniades for mud, Shields with Meyer-Peter–Müller for sand). Kept apart from the
/// [`ErosionModel`], which decides where eroded mass goes, so any law pairs with any model.
///
/// Batched: one call per step over every exposed particle's stress, never one per particle.
pub trait ErosionLaw: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// The stress τ_c (Pa) at or below which the bed does not erode.
    fn critical_stress(&self) -> f32;
    /// Fills `rate[i]` with the erosion rate E (kg/(m²·s)) under shear stress `shear[i]`
    /// (Pa); 0 at or below τ_c, never negative. Both slices have the same length.
    fn rates(&self, shear: &[f32], rate: &mut [f32]);
    /// The law as a WGSL function `fn erosion_rate(tau: f32) -> f32` with its constants
    /// written in, so a GPU backend erodes by the same law without reading it back to the
    /// host; `None` (the default) for a law that exists only on the host.
    fn wgsl(&self) -> Option<String> {
        None
    }
}
