//! The solver's numbers, resolved once from the pipeline at set-up.

use crate::eos::TaitParams;
use glam::Vec3A;
use spherode_core::pipeline::{BoundaryKind, PressureForm, StageSpec};
use spherode_core::registry::EosKind;
use spherode_core::{Aabb, EquationOfState, Phase, Pipeline, Registry, Result};

/// Everything the per-particle loops read, by value (cheap to copy into closures).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Config {
    /// Support radius h (m).
    pub h: f32,
    /// Neighbor radius (m): h times the largest kernel support.
    pub radius: f32,
    /// Fluid rest density ρ0.
    pub rho0: f32,
    /// Particle volume spacing³ (m³): rest density of a particle is its mass over this.
    pub volume: f32,
    /// Dynamic viscosity μ.
    pub mu: f32,
    /// Wall friction viscosity: friction × the effective viscosity μ + ρ0 α ℓ c / 10.
    pub wall_mu: f32,
    /// Monaghan α.
    pub alpha: f32,
    /// Speed of sound of the EOS.
    pub c: f32,
    /// Surface tension σ and |n| threshold.
    pub sigma: f32,
    /// |n| above which the tension force acts.
    pub threshold: f32,
    /// Gravity.
    pub gravity: Vec3A,
    /// XSPH ε.
    pub xsph: f32,
    /// Pressure form.
    pub form: PressureForm,
    /// Wall model, domain and its options.
    pub boundary: BoundaryKind,
    /// The domain box.
    pub domain: Aabb,
    /// No wall or clamp on the top face.
    pub open_top: bool,
    /// Clamp restitution.
    pub restitution: f32,
}

impl Config {
    /// The rest density of a particle: ρ0 for fluid, its own mass over the particle volume
    /// for sediment (a grain is heavier than the water it displaces).
    #[inline(always)]
    pub fn rest_density(&self, phase: Phase, mass: f32) -> f32 {
        if phase == Phase::Fluid {
            self.rho0
        } else {
            mass / self.volume
        }
    }
}

/// The speed the scene can reach by falling: √(2 g H) over the tallest fluid column, plus
/// the fastest initial block velocity (at least 1 m/s, for scenes without gravity).
pub fn expected_top_speed(p: &Pipeline) -> f32 {
    let g = p.sph.gravity.length();
    let floor = p.scene.domain.min.y;
    let mut v: f32 = 0.0;
    for b in &p.scene.fluid {
        let fall = (b.max.y - floor).max(0.0);
        v = v.max((2.0 * g * fall).sqrt() + b.velocity.length());
    }
    v.max(1.0)
}

/// Builds the pipeline's EOS; a `tait` without a speed of sound gets 10× the expected top
/// speed.
pub fn create_eos(p: &Pipeline, registry: &Registry) -> Result<Box<dyn EquationOfState>> {
    let spec: &StageSpec = &p.sph.eos;
    if spec.kind == "tait" {
        let mut params: TaitParams =
            spherode_core::registry::parse_params("eos", "tait", &spec.params)?;
        if params.speed_of_sound.is_none() {
            params.speed_of_sound = Some(10.0 * expected_top_speed(p));
            registry.check::<EosKind>("tait")?;
            return Ok(Box::new(crate::eos::Tait::new(params)?));
        }
    }
    registry.create::<EosKind>(&spec.kind, &spec.params)
}
