//! A plugin erosion model seen as a core [`ErosionModel`]: the plugin proposes a change list,
//! the host checks it whole, applies it and keeps the mass bookkeeping.

use super::call::{call, plugin_error, Handle};
use super::views::{neighbors_view, PackedParticles};
use crate::error::{Error, Result};
use crate::neighborhoods::Neighborhoods;
use crate::particles::{Particles, Phase};
use crate::stages::{ErosionContext, ErosionModel, ErosionStats};
use crate::world::World;
use glam::Vec3A;
use spherode_plugin_abi::{
    ErosionChange, ErosionContextC, ErosionVTable, EROSION_DEPOSIT, EROSION_DETACH,
    EROSION_SUSPEND, EROSION_WEAR,
};
use std::sync::Mutex;

/// Relative change of the total mass a step may show from f32 rounding.
const MASS_TOLERANCE: f64 = 1e-5;

/// An erosion model living in a plugin.
///
/// Each update lends the particles and lists (one call), takes back a list of
/// [`ErosionChange`]s and checks all of it before the world changes: indices in range, each
/// particle changed at most once, the phase each kind needs (wear, detach and suspend act on
/// solids, suspend gives to a fluid neighbour, deposit acts on sediment; walls are never
/// touched), amounts finite and within the erodible mass left (a solid cannot give more
/// than it has: that would make mass). Then it applies them, counts the eroded and deposited
/// mass itself, and checks the total mass is unchanged. A refused list changes nothing;
/// [`ErosionModel::update`] cannot return the error, so it is left for
/// [`super::take_stage_fault`] (which the solver calls right after), naming the plugin and
/// the stage.
pub struct ForeignErosion {
    handle: Handle,
    vt: &'static ErosionVTable,
    scratch: Mutex<Scratch>,
}

#[derive(Default)]
struct Scratch {
    packed: PackedParticles,
    changes: Vec<ErosionChange>,
    touched: Vec<bool>,
}

impl ForeignErosion {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &std::path::Path,
        name: &str,
        vt: &'static ErosionVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignErosion {
            handle,
            vt,
            scratch: Mutex::new(Scratch::default()),
        })
    }

    /// Like [`ErosionModel::update`], but says what went wrong.
    pub fn try_update(
        &self,
        world: &mut World,
        nbrs: &Neighborhoods,
        ctx: &ErosionContext,
        dt: f32,
    ) -> Result<ErosionStats> {
        let mut guard = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let s = &mut *guard;
        let p = &mut world.particles;
        let n = p.len();
        let (path, name) = (&self.handle.path, &self.handle.name);
        let view = s.packed.view(p, path, name)?;
        let nview = neighbors_view(nbrs, n, path, name)?;
        let cctx = ErosionContextC {
            h: ctx.h,
            spacing: ctx.spacing,
            rest_density: ctx.rest_density,
            viscosity: ctx.viscosity,
            gravity: ctx.gravity.to_array(),
            dt,
        };
        s.changes.clear();
        s.changes.resize(
            n,
            ErosionChange {
                particle: 0,
                kind: 0,
                other: 0,
                amount: 0.0,
            },
        );
        let mut written = 0usize;
        let f = self.vt.update;
        // SAFETY: live handle used by one thread at a time (the scratch lock); the views
        // point into `p`, `s.packed` and `nbrs`, unchanged during the call; `changes` holds n.
        call(path, name, "update", |e, l| unsafe {
            f(
                self.handle.ptr,
                &view,
                &nview,
                &cctx,
                s.changes.as_mut_ptr(),
                n,
                &mut written,
                e,
                l,
            )
        })?;
        if written > n {
            return Err(self.bad(format!(
                "update returned {written} changes for {n} particles (at most one per particle)"
            )));
        }
        s.changes.truncate(written);
        s.touched.clear();
        s.touched.resize(n, false);
        for (k, c) in s.changes.iter().enumerate() {
            self.check(p, nbrs, c, &mut s.touched)
                .map_err(|m| self.bad(format!("change #{k} {c:?} refused: {m}")))?;
        }
        let before = p.total_mass();
        let stats = apply(p, &s.changes);
        let after = p.total_mass();
        if (after - before).abs() > MASS_TOLERANCE * before.abs().max(f64::MIN_POSITIVE) {
            return Err(self.bad(format!(
                "the changes took the total mass from {before} kg to {after} kg"
            )));
        }
        Ok(stats)
    }

    /// Why change `c` cannot be applied to `p`, if it cannot.
    fn check(
        &self,
        p: &Particles,
        nbrs: &Neighborhoods,
        c: &ErosionChange,
        touched: &mut [bool],
    ) -> std::result::Result<(), String> {
        let n = p.len();
        let i = c.particle as usize;
        if i >= n {
            return Err(format!("particle {i} is out of range (n = {n})"));
        }
        if std::mem::replace(&mut touched[i], true) {
            return Err(format!("particle {i} is changed twice in one step"));
        }
        if !c.amount.is_finite() {
            return Err(format!("amount {} is not finite", c.amount));
        }
        let phase = p.phase[i];
        let need = |want: Phase, what: &str| {
            if phase == want {
                Ok(())
            } else {
                Err(format!(
                    "{what} needs a {want:?} particle, particle {i} is {phase:?}"
                ))
            }
        };
        match c.kind {
            EROSION_WEAR | EROSION_SUSPEND => {
                let what = if c.kind == EROSION_WEAR {
                    "wear"
                } else {
                    "suspend"
                };
                need(Phase::Solid, what)?;
                let left = p.sediment[i];
                if c.amount <= 0.0 {
                    return Err(format!("{what} amount must be positive, got {}", c.amount));
                }
                if c.amount > left * (1.0 + 1e-6) {
                    return Err(format!(
                        "{what} of {} kg from a solid with {left} kg of erodible mass left would make mass",
                        c.amount
                    ));
                }
                if c.kind == EROSION_SUSPEND {
                    let j = c.other as usize;
                    if j >= n || p.phase[j] != Phase::Fluid {
                        return Err(format!(
                            "suspend must give to a fluid particle, {j} is {:?}",
                            p.phase.get(j)
                        ));
                    }
                    if nbrs.of(i).binary_search(&c.other).is_err() {
                        return Err(format!("suspend gives to {j}, not a neighbour of {i}"));
                    }
                    if c.amount >= p.mass[i] {
                        return Err(format!(
                            "suspend of {} kg from a particle of {} kg",
                            c.amount, p.mass[i]
                        ));
                    }
                }
                Ok(())
            }
            EROSION_DETACH | EROSION_DEPOSIT => {
                let (want, what) = if c.kind == EROSION_DETACH {
                    (Phase::Solid, "detach")
                } else {
                    (Phase::Sediment, "deposit")
                };
                need(want, what)?;
                if c.amount != 0.0 {
                    return Err(format!("{what} takes no amount, got {}", c.amount));
                }
                Ok(())
            }
            other => Err(format!("unknown change kind {other}")),
        }
    }

    fn bad(&self, message: String) -> Error {
        plugin_error(
            &self.handle.path,
            format!("{} (erosion): {message}", self.handle.name),
        )
    }
}

/// Applies checked changes, counting eroded and deposited mass as the built-ins do.
fn apply(p: &mut Particles, changes: &[ErosionChange]) -> ErosionStats {
    let mut stats = ErosionStats::default();
    for c in changes {
        let i = c.particle as usize;
        match c.kind {
            EROSION_WEAR => p.sediment[i] = (p.sediment[i] - c.amount).max(0.0),
            EROSION_SUSPEND => {
                let j = c.other as usize;
                let amount = c.amount.min(p.sediment[i]);
                p.sediment[i] -= amount;
                p.mass[i] -= amount;
                p.sediment[j] += amount;
                stats.eroded_mass += amount as f64;
            }
            EROSION_DETACH => {
                p.phase[i] = Phase::Sediment;
                p.sediment[i] = 0.0;
                p.psi[i] = 0.0;
                p.velocity[i] = Vec3A::ZERO;
                p.acceleration[i] = Vec3A::ZERO;
                p.traction[i] = Vec3A::ZERO;
                stats.eroded_mass += p.mass[i] as f64;
                stats.detached += 1;
            }
            EROSION_DEPOSIT => {
                p.phase[i] = Phase::Solid;
                p.sediment[i] = 0.0;
                p.velocity[i] = Vec3A::ZERO;
                p.acceleration[i] = Vec3A::ZERO;
                stats.deposited_mass += p.mass[i] as f64;
                stats.settled += 1;
            }
            _ => unreachable!("checked before"),
        }
    }
    stats
}

impl ErosionModel for ForeignErosion {
    fn name(&self) -> &str {
        &self.handle.name
    }

    fn update(
        &self,
        world: &mut World,
        neighbors: &Neighborhoods,
        ctx: &ErosionContext,
        dt: f32,
    ) -> ErosionStats {
        match self.try_update(world, neighbors, ctx, dt) {
            Ok(stats) => stats,
            Err(e) => {
                super::fault::raise(e);
                ErosionStats::default()
            }
        }
    }
}
