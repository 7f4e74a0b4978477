//! One force evaluation: walls, neighbor search, density and pressure, forces; the closure
//! the integrator calls.

use super::boundary::clamp;
use super::config::Config;
use super::density::{density_pass, psi_pass, Aux};
use super::forces::{forces_pass, traction_pass, Neighbour};
use super::grains::grain_pass;
use super::normals::normals_pass;
use crate::kernels::KernelImpl;
use crate::neighbors::{SearchImpl, SkinLists, SortedGrid};
use crate::with_kernel;
use spherode_core::pipeline::BoundaryKind;
use spherode_core::{EquationOfState, Neighborhoods, Particles, Phase, PhaseTimes};
use std::time::Instant;

/// The per-step machinery and its reusable buffers (nothing here outlives a step's meaning:
/// the state is all in `World`).
pub(crate) struct Engine {
    pub cfg: Config,
    pub search: SearchImpl,
    /// The lists' Verlet skin: when the search must run, and the candidates it left.
    pub skin: SkinLists,
    pub nbrs: Neighborhoods,
    pub density_k: KernelImpl,
    pub pressure_k: KernelImpl,
    pub viscosity_k: KernelImpl,
    pub tension_k: KernelImpl,
    pub eos: Box<dyn EquationOfState>,
    pub touches: Vec<bool>,
    pub aux: Vec<Aux>,
    /// The force loop's packed per-particle records, reused every evaluation.
    pub packed: Vec<Neighbour>,
    /// The density walk's packed records (`density::pack_sums`), likewise.
    pub sums: Vec<glam::Vec4>,
    pub times: PhaseTimes,
    /// Search and lists over static particles for ψ, kept so that re-deriving ψ after an
    /// erosion step reuses their buffers instead of allocating.
    pub psi_grid: SortedGrid,
    pub psi_nbrs: Neighborhoods,
    /// The step being taken (s): the grains' drag is integrated exactly over it.
    pub step_dt: f32,
    /// Whether the fluid's `normal`s belong to the last evaluation: the force loop writes
    /// them only under surface tension, and [`Engine::normals`] otherwise.
    pub normals_fresh: bool,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

impl Engine {
    /// Brings `acceleration`, `density`, `pressure` and `traction` (and, under surface
    /// tension, `normal`; else [`Engine::normals`] does) up to date with the positions and
    /// velocities (after applying the clamp walls).
    pub fn evaluate(&mut self, p: &mut Particles) {
        self.lists_and_density(p);
        self.forces(p);
    }

    /// Clamp walls, neighbor lists, densities (and EOS pressures).
    pub fn lists_and_density(&mut self, p: &mut Particles) {
        self.lists(p);
        let t = Instant::now();
        let (nb, cfg, eos, aux) = (&self.nbrs, &self.cfg, self.eos.as_ref(), &mut self.aux);
        let sums = &mut self.sums;
        with_kernel!(&self.density_k, |k| density_pass(
            k, nb, p, cfg, eos, aux, sums
        ));
        self.times.density += ms(t);
    }

    /// Clamp walls and neighbor lists for the particles as they are.
    pub fn lists(&mut self, p: &mut Particles) {
        let t = Instant::now();
        // Particle walls hold the fluid; the clamp is then only a backstop at the box.
        match self.cfg.boundary {
            BoundaryKind::Clamp | BoundaryKind::Particles => {
                clamp(p, &self.cfg.domain, self.cfg.restitution, self.cfg.open_top)
            }
        }
        self.rebuild_lists(p);
        self.times.neighbors += ms(t);
    }

    /// Accelerations (and normals, traction) from the densities and pressures as they are.
    pub fn forces(&mut self, p: &mut Particles) {
        self.forces_with(p, true);
    }

    /// An implicit solver's non-pressure accelerations (gravity, viscosity, surface tension,
    /// wall friction, and the walls' hydrostatic share, [`super::forces::wall_pressure`]):
    /// the pressure terms are not evaluated at all. `p.pressure` is what the walls' share
    /// starts from: last step's solved pressure, the best guess at this step's before the
    /// solve (zero where the caller has none).
    pub fn non_pressure_forces(&mut self, p: &mut Particles) {
        self.forces_with(p, false);
    }

    fn forces_with(&mut self, p: &mut Particles, pressure: bool) {
        let t = Instant::now();
        let (nb, cfg) = (&self.nbrs, &self.cfg);
        self.touches.resize(p.len(), false);
        let (kv, ks, touches, aux, packed) = (
            &self.viscosity_k,
            &self.tension_k,
            &mut self.touches,
            &self.aux,
            &mut self.packed,
        );
        match (&self.pressure_k, kv, ks) {
            // Müller's own choice of kernels, fully monomorphized: no match per pair at all.
            (KernelImpl::Spiky(kp), KernelImpl::Viscosity(kv), KernelImpl::Poly6(ks)) => {
                forces_pass(kp, kv, ks, nb, p, cfg, aux, touches, packed, pressure);
                if cfg.traction {
                    traction_pass(kp, kv, nb, p, cfg, touches, pressure);
                }
            }
            // The defaults, likewise.
            (KernelImpl::CubicSpline(kp), KernelImpl::Viscosity(kv), KernelImpl::Poly6(ks)) => {
                forces_pass(kp, kv, ks, nb, p, cfg, aux, touches, packed, pressure);
                if cfg.traction {
                    traction_pass(kp, kv, nb, p, cfg, touches, pressure);
                }
            }
            // Any other combination: the pressure kernel monomorphized, the others matched.
            _ => with_kernel!(&self.pressure_k, |k| {
                forces_pass(k, kv, ks, nb, p, cfg, aux, touches, packed, pressure);
                if cfg.traction {
                    traction_pass(k, kv, nb, p, cfg, touches, pressure);
                }
            }),
        }
        if self.step_dt > 0.0 && p.phase.contains(&Phase::Sediment) {
            let dt = self.step_dt;
            with_kernel!(&self.density_k, |k| grain_pass(
                k,
                nb,
                p,
                cfg,
                &cfg.grains,
                dt
            ));
        }
        self.normals_fresh = cfg.sigma > 0.0;
        self.times.forces += ms(t);
    }

    /// Brings the fluid's colour-field normals up to date with the positions as they are
    /// (see [`super::normals`]), unless the last evaluation wrote them. Changes nothing the
    /// dynamics read, so a run gives the same bits however often it is called.
    pub fn normals(&mut self, p: &mut Particles) {
        if self.normals_fresh || self.nbrs.len() != p.len() || self.aux.len() != p.len() {
            return;
        }
        let (nb, cfg, aux) = (&self.nbrs, &self.cfg, &self.aux);
        with_kernel!(&self.tension_k, |k| normals_pass(k, nb, p, cfg, aux));
        self.normals_fresh = true;
    }

    /// Rebuilds the neighbor lists for the particles as they are, leaving every derived
    /// quantity alone (a checkpointed world carries its forces, computed inside the last step
    /// with that step's intermediate velocities, and only the lists are missing). Wall
    /// particles need no lists of their own: their traction is scattered from the fluid side.
    /// Solid particles keep theirs (erosion reads them).
    pub fn rebuild_lists(&mut self, p: &Particles) {
        self.skin
            .find(&mut self.search, p, self.cfg.radius, &mut self.nbrs);
    }

    /// Recomputes ψ of every static particle with the solver's density kernel: at the
    /// start, and after an erosion step that detached or deposited particles (a changed
    /// particle changes the ψ of its static neighbours, and a deposited grain needs a ψ of
    /// the kernel the density sum uses). Reuses the engine's buffers.
    pub fn compute_psi(&mut self, p: &mut Particles) {
        psi_with(
            &self.density_k,
            p,
            self.cfg.radius,
            self.cfg.rho0,
            self.cfg.wall_weight,
            &mut self.psi_grid,
            &mut self.psi_nbrs,
        );
    }
}

impl Engine {
    /// Computes the ψ the walls as they are now should have into `psi_target` and so starts
    /// relaxing toward it (see [`super::wall_relax`]); the ψ in `p` are left as they were.
    pub fn retarget_psi(&mut self, p: &mut Particles) {
        let mut target = std::mem::take(&mut p.psi_target);
        target.clone_from(&p.psi);
        self.compute_psi(p);
        std::mem::swap(&mut p.psi, &mut target);
        if target != p.psi {
            p.psi_target = target;
        }
    }
}

/// ψ_b = κ ρ0 / Σ_k W(x_b − x_k) over static neighbors (κ = `wall_weight` for the domain's
/// wall layers, 1 for solids), with a search of its own (set-up only).
pub(crate) fn compute_psi(
    k: &KernelImpl,
    p: &mut Particles,
    radius: f32,
    rho0: f32,
    wall_weight: f32,
) {
    let mut grid = SortedGrid::default();
    let mut nb = Neighborhoods::default();
    psi_with(k, p, radius, rho0, wall_weight, &mut grid, &mut nb);
}

/// [`compute_psi`] with caller-owned search buffers.
fn psi_with(
    k: &KernelImpl,
    p: &mut Particles,
    radius: f32,
    rho0: f32,
    wall_weight: f32,
    grid: &mut SortedGrid,
    nb: &mut Neighborhoods,
) {
    let phase = &p.phase;
    grid.find_where(&p.position, radius, &|i| !phase[i].is_dynamic(), nb);
    with_kernel!(k, |kk| psi_pass(kk, nb, p, rho0, wall_weight));
}
