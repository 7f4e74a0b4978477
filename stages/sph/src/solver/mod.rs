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
mod dfsph;
mod dfsph_lists;
mod engine;
mod fluid_quads;
mod forces;
mod grains;
mod iisph;
mod mirror;
mod normals;
mod plugin_pressure;
mod settle;
#[cfg(test)]
mod test_support;
mod timestep;
mod wall_relax;

pub use dfsph::DFSPH_ADVICE;
pub(crate) use engine::compute_psi;
pub use iisph::IISPH_ADVICE;
pub use wall_relax::PSI_RELAX_TIME;

use crate::neighbors::SearchImpl;
use crate::setup::{BlowUpGuard, SphSetup, TimeStepRule};
use crate::with_kernel;
use config::Config;
use engine::Engine;
use glam::Vec3A;
use spherode_core::particles::PermuteScratch;
use spherode_core::{
    ErosionContext, ErosionModel, Error, Integrator, Phase, Registry, Result, Solver, StepStats,
    World,
};
use std::time::Instant;

/// The rayon SPH solver, built from a resolved [`SphSetup`].
pub struct CpuSolver {
    engine: Engine,
    integrator: Box<dyn Integrator>,
    erosion: Option<Box<dyn ErosionModel>>,
    erosion_ctx: ErosionContext,
    /// The phases before the last erosion update, to find deposited grains.
    phases_before: Vec<Phase>,
    time_step: TimeStepRule,
    guard: BlowUpGuard,
    reorder_every: u32,
    xsph: Vec<Vec3A>,
    permute: PermuteScratch,
    stats_buf: Vec<(f64, u32)>,
    /// Whether this solver has checked that the world's forces are current.
    primed: bool,
    /// The implicit pressure solver and its parameters (`None`: WCSPH through the
    /// integrator).
    implicit_solver: Option<Implicit>,
    /// The implicit solvers' scratch (IISPH uses DFSPH's lists, factors and κ).
    dfsph_state: dfsph::DfsphState,
    /// A plugin's pressure solver (`None`: a built-in).
    plugin_pressure: Option<Box<dyn crate::pressure::PressureSolver>>,
    plugin_scratch: plugin_pressure::PluginPressureScratch,
    /// Whether the pressure solver is implicit (its step is CFL on v alone).
    implicit: bool,
}

impl CpuSolver {
    /// The solver for `setup`: its kernels (built-ins monomorphized, others tabulated),
    /// search, EOS, integrator, erosion model and time-step rule, as resolved.
    pub fn new(setup: SphSetup) -> CpuSolver {
        let cfg = Config::from_setup(&setup);
        let sph = &setup.pipeline.sph;
        let erosion_ctx = ErosionContext {
            h: setup.h,
            spacing: setup.spacing,
            rest_density: sph.rest_density,
            viscosity: sph.viscosity,
            gravity: sph.gravity,
        };
        let reorder_every = sph.reorder_every;
        let solver = setup.pressure_solver.as_any();
        let implicit_solver = solver
            .downcast_ref::<crate::pressure::Dfsph>()
            .map(|d| Implicit::Dfsph(d.0))
            .or_else(|| {
                solver
                    .downcast_ref::<crate::pressure::Iisph>()
                    .map(|d| Implicit::Iisph(d.0))
            });
        let implicit = setup.pressure_solver.implicit();
        let plugin_pressure = if setup
            .pressure_solver
            .as_any()
            .is::<crate::pressure::PluginPressure>()
        {
            Some(setup.pressure_solver)
        } else {
            None
        };
        // A built-in implicit solver reads its lists as sets: they stay in the search's cell
        // order, unsorted, unless a plugin erosion model is handed them (the plugin ABI
        // promises ascending lists). Such a search takes no skin (see `SkinLists::find`).
        let cell_order = implicit_solver.is_some()
            && setup.erosion.as_ref().is_none_or(|m| m.as_any().is_some());
        let mut search = setup.search;
        search.set_cell_order(cell_order);
        let k = setup.kernels;
        let engine = Engine {
            cfg,
            search,
            skin: crate::neighbors::SkinLists::new(sph.neighbor_skin),
            nbrs: Default::default(),
            density_k: k.density.kernel,
            pressure_k: k.pressure.kernel,
            viscosity_k: k.viscosity.kernel,
            tension_k: k.surface_tension.kernel,
            eos: setup.eos,
            touches: Vec::new(),
            aux: Vec::new(),
            packed: Vec::new(),
            sums: Vec::new(),
            times: Default::default(),
            psi_grid: Default::default(),
            psi_nbrs: Default::default(),
            step_dt: 0.0,
            normals_fresh: false,
        };
        CpuSolver {
            engine,
            integrator: setup.integrator,
            erosion: setup.erosion,
            erosion_ctx,
            phases_before: Vec::new(),
            time_step: setup.time_step,
            guard: setup.guard,
            reorder_every,
            xsph: Vec::new(),
            permute: PermuteScratch::default(),
            stats_buf: Vec::new(),
            primed: false,
            implicit_solver,
            dfsph_state: Default::default(),
            plugin_pressure,
            plugin_scratch: Default::default(),
            implicit,
        }
    }

    /// Resolves `p` through `registry` and builds the solver: the one-call form for tests
    /// and tools that need no other backend.
    pub fn from_pipeline(p: &spherode_core::Pipeline, registry: &Registry) -> Result<CpuSolver> {
        Ok(CpuSolver::new(SphSetup::resolve(p, registry)?))
    }

    /// The neighbor lists of the last force evaluation (wall particles' lists are empty).
    pub fn neighborhoods(&self) -> &spherode_core::Neighborhoods {
        &self.engine.nbrs
    }

    /// How many evaluations' lists came from a search, and how many from the Verlet skin's
    /// candidates without one (`sph.neighbor_skin`).
    pub fn list_sources(&self) -> (u64, u64) {
        (self.engine.skin.searches, self.engine.skin.reuses)
    }

    /// The numerical speed of sound (m/s) the EOS implies.
    pub fn speed_of_sound(&self) -> f32 {
        self.engine.cfg.c
    }

    /// The support radius h (m).
    pub fn h(&self) -> f32 {
        self.engine.cfg.h
    }

    /// The time-step rule this solver follows.
    pub fn time_step_rule(&self) -> &TimeStepRule {
        &self.time_step
    }

    /// Brings every wall weight ψ that erosion changed to its new value at once (a run
    /// relaxes them over `PSI_RELAX_TIME`, 10 ms); for tools and tests that inspect a world.
    pub fn settle_walls(&mut self, world: &mut World) {
        wall_relax::finish(&mut world.particles);
    }

    /// Computes densities, pressures and forces for `world` as it is, without stepping
    /// (what the first step does for a fresh world); useful to inspect a state.
    pub fn evaluate(&mut self, world: &mut World) {
        self.engine.evaluate(&mut world.particles);
        self.engine.normals(&mut world.particles);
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
            self.engine.normals(&mut world.particles);
        } else {
            // A checkpointed world carries its forces (and any relaxing walls' targets);
            // only the lists are rebuilt.
            self.engine.rebuild_lists(&world.particles);
        }
        self.primed = true;
        Ok(())
    }

    /// Reorders the particles along the last search's spatial sort (its cells, walls last),
    /// so neighbours sit close in memory. The last search's lists belong to the old order.
    fn reorder(&mut self, world: &mut World) {
        let t = Instant::now();
        reorder_by_hint(
            &mut self.engine.search,
            &mut world.particles,
            &mut self.permute,
            &mut [],
        );
        self.engine.times.neighbors += t.elapsed().as_secs_f64() * 1e3;
    }

    /// One step of an implicit solver: DFSPH's (see [`dfsph`]), or IISPH's (see [`iisph`]),
    /// which is DFSPH's without the divergence solve and with its own constant-density solve.
    /// Returns the iterations of the two solves and the divergence solve's final error.
    ///
    /// With `reorder`, the particles (and the solve's warm start) are reordered along the
    /// spatial sort just before the search that follows the position update, which has to run
    /// anyway: reordering costs no search of its own and keeps the warm start.
    fn implicit_step(
        &mut self,
        world: &mut World,
        dt: f32,
        method: Implicit,
        reorder: bool,
    ) -> (u32, u32, f32) {
        let p = &mut world.particles;
        let e = &mut self.engine;
        let st = &mut self.dfsph_state;
        // Particles added from outside (a caller's push) leave the lists short too.
        if !st.fresh || e.nbrs.len() != p.len() {
            e.lists(p);
            density_and_factors(e, p, st);
        }
        // κ carries last step's whole answer: the pressure that holds the fluid up, which does
        // not depend on dt, and the push that removed its density error within that step,
        // which goes as 1/dt². After a jump in the step (a run's first after its settle falls
        // 20×, an implicit run's second rises as much) the mix is wrong either way: start cold.
        if !(0.5..=2.0).contains(&(dt / st.kept_dt)) {
            st.warm = false;
        }
        st.kept_dt = dt;
        // Non-pressure accelerations. (The integration's share of the step is what the
        // other phases leave: `step` takes it as the remainder.)
        e.non_pressure_forces(p);
        crate::integrators::for_dynamic(p, |_, _, v, a| *v += a * dt);
        let t = Instant::now();
        let (density, _) = match &method {
            Implicit::Dfsph(params) => {
                dfsph::solve(&e.nbrs, p, &e.cfg, st, params, dt, dfsph::Solve::Density)
            }
            Implicit::Iisph(params) => iisph::solve(&e.nbrs, p, &e.cfg, st, params, dt),
        };
        e.times.pressure += t.elapsed().as_secs_f64() * 1e3;
        crate::integrators::for_dynamic(p, |_, x, v, _| *x += *v * dt);
        if reorder {
            let t = Instant::now();
            // The density solve just sized κ to the particles.
            reorder_by_hint(&mut e.search, p, &mut self.permute, &mut [&mut st.kappa]);
            e.times.neighbors += t.elapsed().as_secs_f64() * 1e3;
        }
        e.lists(p);
        density_and_factors(e, p, st);
        let t = Instant::now();
        let (divergence, divergence_error) = match &method {
            Implicit::Dfsph(params) if params.divergence_solver => {
                dfsph::solve(&e.nbrs, p, &e.cfg, st, params, dt, dfsph::Solve::Divergence)
            }
            _ => (0, 0.0),
        };
        e.times.pressure += t.elapsed().as_secs_f64() * 1e3;
        // The pressure this step's solves applied (the density pass put the EOS's there):
        // p_i = (κ_i + κ^v_i) ρ_i² / ρ0. Both solves push the particle over the step with
        // the same kick, so both are its pressure: from κ alone most of the wide tank's
        // layers read low against the weight above them, the first above the floor by 1.82 %
        // of ρ0 g H; from both, every layer is within 0.86 %.
        let (dens, phase, kappa_v) = (&p.density, &p.phase, &st.kappa_v);
        for (i, pr) in p.pressure.iter_mut().enumerate() {
            if phase[i].is_dynamic() {
                // IISPH, or DFSPH without its divergence solve, has no κ^v.
                let k = st.kappa[i] + kappa_v.get(i).copied().unwrap_or(0.0);
                *pr = k * dens[i] * dens[i] / e.cfg.rho0;
            }
        }
        st.fresh = true;
        st.warm = true;
        (density, divergence, divergence_error)
    }

    /// Monaghan's XSPH as he wrote it: the position update moves with the smoothed velocity
    /// v + ε Σ (m_j/ρ̄_ij)(v_j − v_i) W_ij while the momentum equation keeps v itself, so it
    /// regularizes particle motion without damping the flow (and its effect per simulated
    /// second does not grow as the step shrinks). Uses the lists of the last evaluation,
    /// which belong to the current positions.
    fn xsph_drift(&mut self, world: &mut World, dt: f32) {
        let engine = &mut self.engine;
        if engine.cfg.xsph <= 0.0 || engine.nbrs.len() != world.particles.len() {
            return;
        }
        let t = Instant::now();
        let (nb, eps) = (&engine.nbrs, engine.cfg.xsph);
        let (p, buf) = (&mut world.particles, &mut self.xsph);
        with_kernel!(&engine.density_k, |k| forces::xsph_pass(k, nb, p, eps, buf));
        let phase = &p.phase;
        p.position
            .iter_mut()
            .zip(buf.iter())
            .zip(phase.iter())
            .filter(|(_, ph)| ph.is_dynamic())
            .for_each(|((x, dv), _)| *x += *dv * dt);
        self.dfsph_state.fresh = false;
        engine.times.forces += t.elapsed().as_secs_f64() * 1e3;
    }
}

impl Solver for CpuSolver {
    fn name(&self) -> &str {
        "cpu"
    }

    fn prepare(&mut self, world: &mut World) -> Result<()> {
        CpuSolver::prepare(self, world)
    }

    /// The fluid's normals, which a step leaves out unless surface tension needs them
    /// ([`normals`]): everything else a CPU step writes into `world` directly.
    fn sync(&mut self, world: &mut World) -> Result<()> {
        self.engine.normals(&mut world.particles);
        Ok(())
    }

    fn step(&mut self, world: &mut World) -> Result<StepStats> {
        let start = Instant::now();
        self.engine.times = Default::default();
        if world.particles.is_empty() {
            return Err(Error::Input("the world has no particles".into()));
        }
        let dt = if self.time_step.adaptive {
            world.dt
        } else {
            self.time_step.dt
        };
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::Invalid(format!("time step {dt} is not positive")));
        }
        if !self.primed {
            // A fresh world (step 0) has no ψ or forces yet; a checkpointed one carries them
            // and needs only its neighbor lists back.
            if world.step == 0 {
                self.engine.compute_psi(&mut world.particles);
                self.engine.evaluate(&mut world.particles);
            } else {
                self.engine.rebuild_lists(&world.particles);
            }
            self.primed = true;
        }
        self.engine.step_dt = dt;
        let reorder = world.step.checked_rem(self.reorder_every as u64) == Some(0);
        // A reorder step and the step before it search at every evaluation, so the reorder
        // follows the sort it would without a skin (an implicit step reorders after its own
        // first search; see `SkinLists::search_every_call`).
        let reorder_next = (world.step + 1).checked_rem(self.reorder_every as u64) == Some(0);
        self.engine.skin.search_every_call(reorder || reorder_next);
        self.xsph_drift(world, dt);
        // An implicit solver reorders inside its step, where a search follows anyway.
        if reorder && self.implicit_solver.is_none() {
            self.reorder(world);
        }
        let mut stats = StepStats {
            dt,
            ..Default::default()
        };
        let plugin = self
            .plugin_pressure
            .as_ref()
            .and_then(|s| s.as_any().downcast_ref::<crate::pressure::PluginPressure>());
        match (self.implicit_solver, plugin) {
            (_, Some(solver)) => {
                let (engine, scratch) = (&mut self.engine, &mut self.plugin_scratch);
                let mut solved = Ok(Default::default());
                self.integrator.step(&mut world.particles, dt, &mut |p| {
                    if solved.is_ok() {
                        solved = plugin_pressure::evaluate(engine, p, dt, solver, scratch);
                    }
                });
                if let Some(e) = self.integrator.take_error() {
                    return Err(e);
                }
                stats.pressure_iterations = solved?.iterations;
            }
            (Some(method), None) => {
                let (density, divergence, error) = self.implicit_step(world, dt, method, reorder);
                stats.pressure_iterations = density;
                stats.divergence_iterations = divergence;
                stats.divergence_error = error;
            }
            (None, None) => {
                let engine = &mut self.engine;
                self.integrator
                    .step(&mut world.particles, dt, &mut |p| engine.evaluate(p));
                if let Some(e) = self.integrator.take_error() {
                    return Err(e);
                }
            }
        }
        world.time += dt as f64;
        world.step += 1;
        self.guard.check(&world.particles, world.step, world.time)?;

        if let Some(model) = &self.erosion {
            let t = Instant::now();
            self.phases_before.clone_from(&world.particles.phase);
            let e = model.update(world, &self.engine.nbrs, &self.erosion_ctx, dt);
            // A plugin model's refused change list (its trait cannot return the error).
            if let Some(fault) = spherode_core::plugin_host::take_stage_fault() {
                return Err(fault);
            }
            stats.eroded_mass = e.eroded_mass;
            stats.deposited_mass = e.deposited_mass;
            if e.detached + e.settled > 0 {
                // ψ of the changed particles' static neighbours is stale, and a deposited
                // grain carries the model's poly6 ψ: re-derive all with the density kernel,
                // and let the walls relax to them (a deposited grain from nothing).
                wall_relax::zero_deposited(&mut world.particles, &self.phases_before);
                self.engine.retarget_psi(&mut world.particles);
                self.dfsph_state.fresh = false;
            }
            self.engine.times.erosion += t.elapsed().as_secs_f64() * 1e3;
        }
        if !world.particles.psi_target.is_empty() {
            wall_relax::relax(&mut world.particles, dt);
            self.dfsph_state.fresh = false;
        }
        let (v_max, a_max) = timestep::extremes(&world.particles);
        // An implicit solver's accelerations hold no stiffness limit: its step is CFL on v.
        let a_max = if self.implicit { 0.0 } else { a_max };
        world.dt = self.time_step.next(v_max, a_max, world.step, world.time)?;
        stats.max_speed = v_max;
        stats.density_error =
            timestep::density_error(&world.particles, &self.engine.cfg, &mut self.stats_buf);
        let mut times = self.engine.times;
        let total = start.elapsed().as_secs_f64() * 1e3;
        times.integrate = (total
            - times.neighbors
            - times.density
            - times.forces
            - times.pressure
            - times.erosion)
            .max(0.0);
        stats.times = times;
        Ok(stats)
    }
}

/// The built-in implicit pressure solvers the CPU runs with its own loops.
#[derive(Debug, Clone, Copy)]
enum Implicit {
    /// Divergence-free SPH.
    Dfsph(crate::pressure::DfsphParams),
    /// Implicit incompressible SPH.
    Iisph(crate::pressure::IisphParams),
}

/// Applies the last search's spatial permutation to `p` and to each of `extra` (per-particle
/// state of the solver's own, as long as `p`); nothing happens when the search has no hint for
/// the particles as they are.
fn reorder_by_hint(
    search: &mut SearchImpl,
    p: &mut spherode_core::Particles,
    scratch: &mut PermuteScratch,
    extra: &mut [&mut Vec<f32>],
) {
    let Some(hint) = search.reorder_hint() else {
        return;
    };
    if hint.len() != p.len() {
        return;
    }
    p.permute(hint, scratch);
    for values in extra.iter_mut() {
        spherode_core::particles::permute_values(values, hint, scratch);
    }
    search.hint_applied();
}

/// Densities, DFSPH's fluid pairs and wall sums, and its factors α, for the lists `e`
/// holds, in one walk of them (timed as the density phase).
fn density_and_factors(
    e: &mut Engine,
    p: &mut spherode_core::Particles,
    st: &mut dfsph::DfsphState,
) {
    let t = Instant::now();
    let (nb, cfg, eos, aux) = (&e.nbrs, &e.cfg, e.eos.as_ref(), &mut e.aux);
    with_kernel!(&e.density_k, |k| dfsph_lists::density_and_lists_pass(
        k,
        nb,
        p,
        cfg,
        eos,
        aux,
        &mut st.lists
    ));
    e.times.density += t.elapsed().as_secs_f64() * 1e3;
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
