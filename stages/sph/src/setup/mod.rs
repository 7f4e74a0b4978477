//! The pipeline's SPH settings resolved once, through the registry, into the one value every
//! backend consumes ([`SphSetup`]): kernels per role with their params, the equation of state
//! with its speed of sound decided here, the neighbor search, integrator, erosion model,
//! time-step rule and blow-up guard. Two backends handed the same `SphSetup` cannot read a
//! pipeline differently.

mod grains;
mod guard;
mod kernels;
mod lattice;
mod time_step;
mod walls;

pub use grains::{GrainSettling, BED_FRICTION};
pub use guard::BlowUpGuard;
pub use kernels::{KernelSet, ResolvedKernel};
pub use lattice::lattice_volume;
pub use time_step::TimeStepRule;
pub use walls::WallModel;

use crate::eos::TaitParams;
use crate::neighbors::SearchImpl;
use crate::pressure::{PressureSolver, PressureSolverKind};
use spherode_core::pipeline::{validate_physics, validate_stages};
use spherode_core::registry::{parse_params, EosKind, IntegratorKind};
use spherode_core::{EquationOfState, ErosionModel, Integrator, Pipeline, Registry, Result};

/// Everything a backend needs to advance a world, decided once from a pipeline.
pub struct SphSetup {
    /// The pipeline this was resolved from (scene, run and erosion settings).
    pub pipeline: Pipeline,
    /// Support radius h (m): where every kernel reaches zero.
    pub h: f32,
    /// Particle spacing (m).
    pub spacing: f32,
    /// Volume of one particle, 1/Σ W over the rest lattice (m³): a particle's mass is its
    /// rest density times this, so the initial lattice sums to its rest density exactly.
    pub particle_volume: f32,
    /// The kernel of each role.
    pub kernels: KernelSet,
    /// Where wall particles sit and what they weigh.
    pub walls: WallModel,
    /// The equation of state.
    pub eos: Box<dyn EquationOfState>,
    /// The numerical speed of sound c (m/s) the EOS implies, decided once here (for
    /// `tait` without one: 10× the scene's expected top speed √(2 g H)).
    pub speed_of_sound: f32,
    /// The neighbor search.
    pub search: SearchImpl,
    /// The time integrator.
    pub integrator: Box<dyn Integrator>,
    /// How pressure is found.
    pub pressure_solver: Box<dyn PressureSolver>,
    /// The erosion model, if the pipeline has one.
    pub erosion: Option<Box<dyn ErosionModel>>,
    /// How detached grains move through the water.
    pub grains: GrainSettling,
    /// How the time step is chosen.
    pub time_step: TimeStepRule,
    /// When a run counts as blown up.
    pub guard: BlowUpGuard,
    /// The backend the pipeline names (`cpu`, `wgpu`).
    pub backend: String,
}

impl std::fmt::Debug for SphSetup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SphSetup")
            .field("h", &self.h)
            .field("spacing", &self.spacing)
            .field("particle_volume", &self.particle_volume)
            .field("kernels", &self.kernels)
            .field("walls", &self.walls)
            .field("eos", &self.eos.name())
            .field("speed_of_sound", &self.speed_of_sound)
            .field("search", &self.search.name())
            .field("integrator", &self.integrator.name())
            .field("pressure_solver", &self.pressure_solver.name())
            .field(
                "erosion",
                &self.erosion.as_ref().map(|e| e.name().to_string()),
            )
            .field("grains", &self.grains)
            .field("time_step", &self.time_step)
            .field("guard", &self.guard)
            .field("backend", &self.backend)
            .finish()
    }
}

impl SphSetup {
    /// Resolves `p` through `registry` (plugins loaded first). Checks the stages and the
    /// physics once, here.
    pub fn resolve(p: &Pipeline, registry: &Registry) -> Result<SphSetup> {
        validate_stages(p, registry)?;
        validate_physics(p)?;
        let sph = &p.sph;
        let spacing = p.scene.spacing;
        let h = sph.support_ratio * spacing;
        let kernels = KernelSet::resolve(&sph.kernels, h, registry)?;
        let particle_volume = lattice_volume(&kernels.density.kernel, spacing);
        let walls = WallModel::calibrate(
            &kernels.density.kernel,
            spacing,
            particle_volume,
            sph.boundary.layers,
        );
        let mut eos = create_eos(p, registry)?;
        eos.prepare(sph.rest_density)?;
        let c = eos.speed_of_sound(sph.rest_density);
        let integrator =
            registry.create::<IntegratorKind>(&sph.integrator.kind, &sph.integrator.params)?;
        let erosion = crate::erosion::create_model(registry, p)?;
        let grains = GrainSettling::resolve(p)?;
        let search = SearchImpl::from_spec(&sph.neighbor_search, registry)?;
        let pressure_solver = registry
            .create::<PressureSolverKind>(&sph.pressure_solver.kind, &sph.pressure_solver.params)?;
        // An implicit solver's step is bound by the flow speed alone (CFL on v, not c + v).
        let c_step = if pressure_solver.implicit() { 0.0 } else { c };
        let time_step = TimeStepRule::new(&sph.time_step, h, c_step, wall_viscosity(p, h, c), sph);
        Ok(SphSetup {
            pipeline: p.clone(),
            h,
            spacing,
            particle_volume,
            kernels,
            walls,
            eos,
            speed_of_sound: c,
            search,
            integrator,
            pressure_solver,
            erosion,
            grains,
            time_step,
            guard: BlowUpGuard {
                max_speed: sph.max_speed,
            },
            backend: sph.backend.as_str().to_string(),
        })
    }

    /// The neighbor radius (m): h times the largest kernel support.
    pub fn radius(&self) -> f32 {
        self.kernels.radius().max(self.h)
    }

    /// 1/(1 − W(0) V0): the Shepard sum Σ V_j W_ij of water around a grain deep in it lacks
    /// only the self term a fluid particle would have, so this scales it to an immersion of
    /// 1 (every backend's grain drag reads it).
    pub fn grain_fill_norm(&self) -> f32 {
        use crate::kernels::SphKernel;
        let w0 = self.kernels.density.kernel.w(0.0, 0.0);
        1.0 / (1.0 - w0 * self.particle_volume).max(0.1)
    }
}

/// The wall-friction viscosity (Pa·s): `friction` times the fluid's whole effective viscosity,
/// μ plus Monaghan's artificial viscosity, which acts like ρ0 α ℓ c / 10 in 3D (ℓ = h/2); so
/// friction = 1 is a no-slip wall as viscous as the bulk.
pub fn wall_viscosity(p: &Pipeline, h: f32, c: f32) -> f32 {
    let sph = &p.sph;
    let effective =
        sph.viscosity + sph.rest_density * sph.artificial_viscosity * 0.5 * h * c / 10.0;
    sph.boundary.friction * effective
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

/// The pipeline's EOS through the registry; a `tait` without a speed of sound gets 10× the
/// expected top speed, written into its params so every backend builds the same law.
fn create_eos(p: &Pipeline, registry: &Registry) -> Result<Box<dyn EquationOfState>> {
    let spec = &p.sph.eos;
    let mut params = spec.params.clone();
    if spec.kind == "tait" {
        let tait: TaitParams = parse_params("eos", "tait", &spec.params)?;
        if tait.speed_of_sound.is_none() {
            let c = 10.0 * expected_top_speed(p);
            params = ron::from_str(&format!(
                "(speed_of_sound: Some({c:?}), gamma: {:?}, clamp_negative: {})",
                tait.gamma, tait.clamp_negative
            ))
            .map_err(|e| spherode_core::Error::Invalid(format!("eos params: {e}")))?;
        }
    }
    registry.create::<EosKind>(&spec.kind, &params)
}
