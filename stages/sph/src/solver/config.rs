//! The solver's numbers, resolved once from the pipeline at set-up.

use crate::setup::{wall_viscosity, SphSetup};
use glam::Vec3A;
use spherode_core::pipeline::{BoundaryKind, PressureForm};
use spherode_core::Aabb;

/// Everything the per-particle loops read, by value (cheap to copy into closures).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Config {
    /// Support radius h (m).
    pub h: f32,
    /// Neighbor radius (m): h times the largest kernel support.
    pub radius: f32,
    /// Fluid rest density ρ0.
    pub rho0: f32,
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
    /// κ of the wall weights ψ_b = κ ρ0 / Σ W.
    pub wall_weight: f32,
    /// Collect the fluid's force on static particles: only an erosion model reads it, and
    /// the serial pass over every particle touching a wall costs a tenth of a step.
    pub traction: bool,
    /// How sediment grains move through the water.
    pub grains: super::grains::GrainConfig,
    /// Clamp walls as mirrors (see [`super::mirror`]): the clamp wall model under an explicit
    /// pressure solver, whose forces the images enter; `None` otherwise.
    pub mirrors: Option<super::mirror::Mirrors>,
}

impl Config {
    /// The numbers of `setup`, as the per-particle loops read them.
    pub fn from_setup(setup: &SphSetup) -> Config {
        let p = &setup.pipeline;
        let sph = &p.sph;
        let b = &sph.boundary;
        let c = setup.speed_of_sound;
        Config {
            h: setup.h,
            radius: setup.radius(),
            rho0: sph.rest_density,
            mu: sph.viscosity,
            wall_mu: wall_viscosity(p, setup.h, c),
            alpha: sph.artificial_viscosity,
            c,
            sigma: sph.surface_tension.coefficient,
            threshold: sph.surface_tension.threshold,
            gravity: sph.gravity.into(),
            xsph: sph.xsph,
            form: sph.pressure_form,
            boundary: b.kind,
            domain: p.scene.domain,
            open_top: b.open_top,
            restitution: b.restitution,
            wall_weight: setup.walls.weight,
            traction: setup.erosion.is_some(),
            grains: super::grains::GrainConfig {
                law: setup.grains,
                fill_norm: setup.grain_fill_norm(),
            },
            mirrors: (b.kind == BoundaryKind::Clamp && !setup.pressure_solver.implicit())
                .then(|| super::mirror::Mirrors::new(&p.scene.domain, b.open_top, setup.h)),
        }
    }
}
