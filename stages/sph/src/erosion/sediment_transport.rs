//! `sediment_transport`: erosion, suspension, settling and deposition, after Krištof, Beneš,
//! Křivánek & Šťava 2009, "Hydraulic Erosion Using Smoothed Particle Hydrodynamics".
//!
//! One step:
//! 1. Erosion: each exposed solid particle spends erodible mass at E(τ)·A (the erosion law). A share
//!    (`suspended_fraction`) of it leaves the particle into the `sediment` carried by its
//!    fluid neighbours; the rest stays with it. When its erodible mass is spent it detaches as
//!    a `Sediment` grain that keeps the mass it still has.
//! 2. Capacity: a fluid particle carries up to K_c·|v|·m. Beyond that, the excess settles out
//!    at `settling_speed`: to the solid particles it touches (deposition: the bed gains mass
//!    and erodible mass) and to the fluid particles below it (sinking through the water).
//! 3. Deposition of grains: a grain slower than `deposition_speed` that lies on the bed (a
//!    solid, or a wall if allowed) for `rest_time` becomes `Solid` again, fully erodible.
//!
//! Every transfer is subtracted from one particle and added to others in the same step, so
//! total mass changes only by f32 round-off. Limitation: deposited mass makes bed particles
//! heavier rather than adding new ones, so the bed does not grow in volume.

use super::erode::{detach, erosion_pass, spends_all};
use super::params::SedimentTransportParams;
use super::scratch::Scratch;
use super::transport::{gather_pass, give_pass, TransportSetup};
use glam::Vec3A;
use spherode_core::{
    ErosionContext, ErosionLaw, ErosionModel, ErosionStats, Neighborhoods, Particles, Phase, World,
};
use std::sync::{Arc, Mutex};

/// The `sediment_transport` model.
pub struct SedimentTransport {
    params: SedimentTransportParams,
    law: Arc<dyn ErosionLaw>,
    scratch: Mutex<Scratch>,
}

impl SedimentTransport {
    /// A model with these (validated) parameters.
    pub fn new(params: SedimentTransportParams) -> spherode_core::Result<Self> {
        params.validate()?;
        Ok(SedimentTransport {
            params,
            law: super::laws::default_law(),
            scratch: Mutex::new(Scratch::default()),
        })
    }

    /// A model with these (validated) parameters that erodes by `law`.
    pub fn with_law(
        params: SedimentTransportParams,
        law: Arc<dyn ErosionLaw>,
    ) -> spherode_core::Result<Self> {
        let mut model = Self::new(params)?;
        model.law = law;
        Ok(model)
    }

    /// The parameters in force.
    pub fn params(&self) -> &SedimentTransportParams {
        &self.params
    }

    /// The erosion law the model erodes by (a device backend runs its WGSL).
    pub fn law(&self) -> &Arc<dyn ErosionLaw> {
        &self.law
    }

    fn setup(&self, ctx: &ErosionContext, dt: f32) -> TransportSetup {
        let q = &self.params;
        let g = Vec3A::from(ctx.gravity);
        TransportSetup {
            h: ctx.h,
            down: if g.length_squared() > 0.0 {
                g.normalize()
            } else {
                Vec3A::ZERO
            },
            capacity: q.capacity,
            settle_depth: q.settling_speed * dt,
            spacing: ctx.spacing,
            suspended_fraction: q.suspended_fraction,
            deposition_speed: q.deposition_speed,
            contact: q.contact_distance * ctx.spacing,
            walls: q.deposit_on_walls,
            rest_density: ctx.rest_density,
            dt,
        }
    }
}

impl ErosionModel for SedimentTransport {
    fn name(&self) -> &str {
        "sediment_transport"
    }

    fn update(
        &self,
        world: &mut World,
        neighbors: &Neighborhoods,
        ctx: &ErosionContext,
        dt: f32,
    ) -> ErosionStats {
        let mut guard = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let s = &mut *guard;
        let p = &mut world.particles;
        let t = self.setup(ctx, dt);
        s.prepare(p.len());
        let law = self.params.shear();
        erosion_pass(p, neighbors, ctx, dt, &law, self.law.as_ref(), s);
        give_pass(
            p,
            neighbors,
            &t,
            &s.spent,
            &mut s.out,
            &mut s.share,
            &mut s.rest,
            &mut s.psi,
        );
        gather_pass(p, neighbors, t.h, t.down, &s.out, &s.share, &mut s.gain);
        apply(p, s, self.params.rest_time)
    }

    fn set_law(&mut self, law: Arc<dyn ErosionLaw>) -> bool {
        self.law = law;
        true
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}

/// Books every particle's gives and gains, detaches spent solids and deposits resting
/// grains. Serial and in index order, so the statistics sum the same way on any machine.
fn apply(p: &mut Particles, s: &Scratch, rest_time: f32) -> ErosionStats {
    let mut stats = ErosionStats::default();
    for i in 0..p.len() {
        match p.phase[i] {
            Phase::Solid => {
                let (spent, out, gain) = (s.spent[i], s.out[i], s.gain[i]);
                if spent <= 0.0 && gain <= 0.0 {
                    continue;
                }
                let left = p.sediment[i];
                p.mass[i] += gain - out;
                stats.eroded_mass += out as f64;
                stats.deposited_mass += gain as f64;
                if spends_all(spent, left) && gain <= 0.0 {
                    stats.eroded_mass += p.mass[i] as f64;
                    stats.detached += 1;
                    detach(p, i);
                } else {
                    p.sediment[i] = (left - spent).max(0.0) + gain;
                }
            }
            Phase::Fluid => {
                let (out, gain) = (s.out[i], s.gain[i]);
                if out > 0.0 || gain > 0.0 {
                    p.sediment[i] += gain - out;
                }
            }
            Phase::Sediment => {
                let rest = s.rest[i];
                if rest < 0.0 {
                    p.sediment[i] = 0.0;
                } else if rest >= rest_time {
                    stats.deposited_mass += p.mass[i] as f64;
                    stats.settled += 1;
                    settle(p, i, s.psi[i]);
                } else {
                    p.sediment[i] = rest;
                }
            }
            Phase::Boundary => {}
        }
    }
    stats
}

/// Turns grain `i` into a bed particle: static, wall-like for the fluid (ψ), and erodible
/// all over again.
fn settle(p: &mut Particles, i: usize, psi: f32) {
    p.phase[i] = Phase::Solid;
    p.velocity[i] = Vec3A::ZERO;
    p.acceleration[i] = Vec3A::ZERO;
    p.traction[i] = Vec3A::ZERO;
    p.psi[i] = psi;
    p.sediment[i] = p.mass[i];
    // New surface: nothing has worn away above a deposited grain.
    if let Some(d) = p.depth.get_mut(i) {
        *d = 0.0;
    }
}
