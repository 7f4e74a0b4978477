//! The CPU solver: Müller et al. 2003 SPH with rayon over particles.
//!
//! Every step: (maybe) reorder particles along the sorted grid, then the integrator moves
//! the particles and calls one force evaluation ([`engine::Engine::evaluate`]), then XSPH,
//! the blow-up guard, erosion and the next adaptive time step. All state lives in
//! [`World`] (accelerations included), so a world saved after any step and stepped by a new
//! solver continues exactly as the uninterrupted run.

mod boundary;
mod config;
mod density;
mod engine;
mod forces;
mod timestep;

pub use config::expected_top_speed;
pub(crate) use engine::compute_psi;

use crate::kernels::{KernelImpl, SphKernel};
use crate::neighbors::SearchImpl;
use crate::with_kernel;
use config::Config;
use engine::Engine;
use glam::Vec3A;
use spherode_core::particles::PermuteScratch;
use spherode_core::pipeline::{SphSettings, TimeStep};
use spherode_core::registry::IntegratorKind;
use spherode_core::{
    Aabb, ErosionContext, ErosionModel, Error, Integrator, Phase, Pipeline, Registry, Result,
    Solver, StepStats, World,
};
use std::time::Instant;

/// The rayon SPH solver, built from a pipeline and a registry.
pub struct CpuSolver {
    engine: Engine,
    integrator: Box<dyn Integrator>,
    erosion: Option<Box<dyn ErosionModel>>,
    erosion_ctx: ErosionContext,
    time_step: TimeStep,
    max_speed: f32,
    reorder_every: u32,
    xsph: Vec<Vec3A>,
    permute: PermuteScratch,
    stats_buf: Vec<(f64, u32)>,
    /// Whether this solver has checked that the world's forces are current.
    primed: bool,
}

impl CpuSolver {
    /// Builds the solver the pipeline describes: kernels per role (built-ins monomorphized,
    /// others tabulated), the neighbor search, EOS, integrator and erosion model.
    pub fn new(p: &Pipeline, registry: &Registry, world: &World) -> Result<CpuSolver> {
        let sph: &SphSettings = &p.sph;
        let spacing = if world.spacing > 0.0 {
            world.spacing
        } else {
            p.scene.spacing
        };
        let h = sph.support_ratio * spacing;
        let k = &sph.kernels;
        let density_k = KernelImpl::resolve(&k.density, h, registry)?;
        let pressure_k = KernelImpl::resolve(&k.pressure, h, registry)?;
        let viscosity_k = KernelImpl::resolve(&k.viscosity, h, registry)?;
        let tension_k = KernelImpl::resolve(&k.surface_tension, h, registry)?;
        let radius = [&density_k, &pressure_k, &viscosity_k, &tension_k]
            .iter()
            .map(|k| k.radius())
            .fold(h, f32::max);
        let eos = config::create_eos(p, registry)?;
        let domain: Aabb = world.domain.unwrap_or(p.scene.domain);
        let b = &sph.boundary;
        let c = eos.speed_of_sound(sph.rest_density);
        // Monaghan's artificial viscosity acts like a kinematic viscosity α ℓ c / 10 in 3D
        // (ℓ = h/2); wall friction scales the fluid's whole effective viscosity, so
        // friction = 1 is a no-slip wall as viscous as the bulk.
        let effective_mu =
            sph.viscosity + sph.rest_density * sph.artificial_viscosity * 0.5 * h * c / 10.0;
        let cfg = Config {
            h,
            radius,
            rho0: sph.rest_density,
            volume: spacing * spacing * spacing,
            mu: sph.viscosity,
            wall_mu: b.friction * effective_mu,
            alpha: sph.artificial_viscosity,
            c,
            sigma: sph.surface_tension.coefficient,
            threshold: sph.surface_tension.threshold,
            gravity: sph.gravity.into(),
            xsph: sph.xsph,
            form: sph.pressure_form,
            boundary: b.kind,
            domain,
            open_top: b.open_top,
            restitution: b.restitution,
        };
        let integrator =
            registry.create::<IntegratorKind>(&sph.integrator.kind, &sph.integrator.params)?;
        // Through `create_model`, so the scene's solid material (critical stress,
        // erodibility) reaches the model where its params leave them out.
        let erosion = crate::erosion::create_model(registry, p)?;
        let engine = Engine {
            cfg,
            search: SearchImpl::from_spec(&sph.neighbor_search, registry)?,
            nbrs: Default::default(),
            density_k,
            pressure_k,
            viscosity_k,
            tension_k,
            eos,
            touches: Vec::new(),
            aux: Vec::new(),
            times: Default::default(),
            psi_grid: Default::default(),
            psi_nbrs: Default::default(),
        };
        Ok(CpuSolver {
            engine,
            integrator,
            erosion,
            erosion_ctx: ErosionContext {
                h,
                spacing,
                rest_density: sph.rest_density,
                viscosity: sph.viscosity,
                gravity: sph.gravity,
            },
            time_step: sph.time_step,
            max_speed: sph.max_speed,
            reorder_every: sph.reorder_every,
            xsph: Vec::new(),
            permute: PermuteScratch::default(),
            stats_buf: Vec::new(),
            primed: false,
        })
    }

    /// The neighbor lists of the last force evaluation (wall particles' lists are empty).
    pub fn neighborhoods(&self) -> &spherode_core::Neighborhoods {
        &self.engine.nbrs
    }

    /// The numerical speed of sound (m/s) the EOS implies.
    pub fn speed_of_sound(&self) -> f32 {
        self.engine.cfg.c
    }

    /// The support radius h (m).
    pub fn h(&self) -> f32 {
        self.engine.cfg.h
    }

    /// Computes densities, pressures and forces for `world` as it is, without stepping
    /// (what the first step does for a fresh world); useful to inspect a state.
    pub fn evaluate(&mut self, world: &mut World) {
        self.engine.evaluate(&mut world.particles);
    }

    /// Fills the derived state of a fresh world (ψ with this solver's density kernel,
    /// densities, pressures, accelerations) without advancing it, so frame 0 is complete and
    /// another backend can start from it. A world that has already stepped is left alone.
    pub fn prepare(&mut self, world: &mut World) -> Result<()> {
        if world.particles.is_empty() {
            return Err(Error::Input("the world has no particles".into()));
        }
        if world.step == 0 {
            self.engine.compute_psi(&mut world.particles);
            self.engine.evaluate(&mut world.particles);
        }
        self.primed = true;
        Ok(())
    }

    fn reorder(&mut self, world: &mut World) {
        let t = Instant::now();
        let p = &mut world.particles;
        // Only the sort is wanted: ask for no lists.
        self.engine.search.find_where(
            &p.position,
            self.engine.cfg.radius,
            &|_| false,
            &mut self.engine.nbrs,
        );
        if let Some(hint) = self.engine.search.reorder_hint() {
            if hint.len() == p.len() {
                p.permute(hint, &mut self.permute);
            }
        }
        self.engine.times.neighbors += t.elapsed().as_secs_f64() * 1e3;
    }
}

impl Solver for CpuSolver {
    fn name(&self) -> &str {
        "cpu"
    }

    fn prepare(&mut self, world: &mut World) -> Result<()> {
        CpuSolver::prepare(self, world)
    }

    fn step(&mut self, world: &mut World) -> Result<StepStats> {
        let start = Instant::now();
        self.engine.times = Default::default();
        if world.particles.is_empty() {
            return Err(Error::Input("the world has no particles".into()));
        }
        if world.step.checked_rem(self.reorder_every as u64) == Some(0) {
            self.reorder(world);
        }
        if !self.primed {
            // A fresh world (step 0) has no forces yet; a checkpointed one carries them.
            if world.step == 0 {
                self.engine.compute_psi(&mut world.particles);
                self.engine.evaluate(&mut world.particles);
            }
            self.primed = true;
        }
        let dt = if self.time_step.adaptive {
            world.dt
        } else {
            self.time_step.dt
        };
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::Invalid(format!("time step {dt} is not positive")));
        }
        let engine = &mut self.engine;
        self.integrator
            .step(&mut world.particles, dt, &mut |p| engine.evaluate(p));
        if engine.cfg.xsph > 0.0 {
            let t = Instant::now();
            let (nb, eps) = (&engine.nbrs, engine.cfg.xsph);
            let (p, buf) = (&mut world.particles, &mut self.xsph);
            with_kernel!(&engine.density_k, |k| forces_xsph(k, nb, p, eps, buf));
            engine.times.forces += t.elapsed().as_secs_f64() * 1e3;
        }
        world.time += dt as f64;
        world.step += 1;
        timestep::guard(&world.particles, self.max_speed, world.step, world.time)?;

        let mut stats = StepStats {
            dt,
            ..Default::default()
        };
        if let Some(model) = &self.erosion {
            let t = Instant::now();
            let e = model.update(world, &self.engine.nbrs, &self.erosion_ctx, dt);
            stats.eroded_mass = e.eroded_mass;
            stats.deposited_mass = e.deposited_mass;
            if e.detached + e.settled > 0 {
                // ψ of the changed particles' static neighbours is stale, and a deposited
                // grain carries the model's poly6 ψ: re-derive all with the density kernel.
                self.engine.compute_psi(&mut world.particles);
            }
            self.engine.times.erosion += t.elapsed().as_secs_f64() * 1e3;
        }
        let (v_max, a_max) = timestep::extremes(&world.particles);
        world.dt = timestep::next_dt(
            &self.time_step,
            &self.engine.cfg,
            v_max,
            a_max,
            world.step,
            world.time,
        )?;
        stats.max_speed = v_max;
        stats.density_error =
            timestep::density_error(&world.particles, &self.engine.cfg, &mut self.stats_buf);
        let mut times = self.engine.times;
        let total = start.elapsed().as_secs_f64() * 1e3;
        times.integrate =
            (total - times.neighbors - times.density - times.forces - times.erosion).max(0.0);
        stats.times = times;
        Ok(stats)
    }
}

fn forces_xsph<K: SphKernel>(
    k: &K,
    nb: &spherode_core::Neighborhoods,
    p: &mut spherode_core::Particles,
    eps: f32,
    buf: &mut Vec<Vec3A>,
) {
    forces::xsph_pass(k, nb, p, eps, buf);
}

/// Counts particles of each phase (fluid, solid, sediment, boundary).
pub fn phase_counts(world: &World) -> [usize; 4] {
    let mut c = [0; 4];
    for ph in &world.particles.phase {
        c[match ph {
            Phase::Fluid => 0,
            Phase::Solid => 1,
            Phase::Sediment => 2,
            Phase::Boundary => 3,
        }] += 1;
    }
    c
}
