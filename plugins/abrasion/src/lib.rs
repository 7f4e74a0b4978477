//! Example plugin `abrasion`: an abrasion law, `abrasion.wear`.
//!
//! An exposed solid particle b (one with fluid neighbours) loses erodible mass at the rate
//!
//! ṁ_b = k · |T_b| · ū_b   when |T_b| / s² > τ_c,
//!
//! the power the flow spends rubbing it (Archard-like wear ∝ force × sliding speed): T_b is
//! the traction the solver left on it, ū_b the mass-weighted mean speed of its fluid
//! neighbours, s the spacing, k the abrasivity (kg/J). When a particle has spent all its
//! erodible mass it detaches as sediment. With `suspend: true` the worn mass goes into the
//! fastest fluid neighbour as suspended sediment instead (mass moves, the total stays).
//! Every change goes through the host's checked change list; nothing deposits. The
//! pipeline's erosion law (`erosion.law`) is not used: this model is its own law.

use serde::Deserialize;
use spherode_plugin_abi::{
    declare_plugin, ErosionChange, ErosionContextC, NeighborsRef, ParticlesRef, PluginErosion,
    EROSION_DETACH, EROSION_SUSPEND, EROSION_WEAR, PHASE_FLUID, PHASE_SOLID,
};
use std::ffi::CStr;

/// Parameters of `abrasion.wear`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// k (kg/J): mass worn per joule of rubbing.
    pub abrasivity: f32,
    /// τ_c (Pa): below |T|/s² nothing wears.
    pub critical_stress: f32,
    /// Put worn mass into the fastest fluid neighbour instead of only wearing.
    pub suspend: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            abrasivity: 1.0,
            critical_stress: 0.0,
            suspend: false,
        }
    }
}

/// The abrasion model.
pub struct Abrasion {
    k: f32,
    critical_stress: f32,
    suspend: bool,
}

fn norm(v: [f32; 3]) -> f32 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl PluginErosion for Abrasion {
    const NAME: &'static CStr = c"wear";
    const SUMMARY: &'static CStr =
        c"abrasion: wear = k |traction| x mean flow speed, then detachment (plugin)";

    fn new(params: &str) -> Result<Self, String> {
        let p: Params =
            ron::from_str(params).map_err(|e| format!("abrasion.wear: bad params: {e}"))?;
        let k = p.abrasivity;
        if !(k.is_finite() && k >= 0.0) {
            return Err(format!("abrasion.wear: abrasivity must be ≥ 0, got {k}"));
        }
        if !(p.critical_stress.is_finite() && p.critical_stress >= 0.0) {
            return Err(format!(
                "abrasion.wear: critical_stress must be ≥ 0, got {}",
                p.critical_stress
            ));
        }
        Ok(Abrasion {
            k,
            critical_stress: p.critical_stress,
            suspend: p.suspend,
        })
    }

    fn update(
        &mut self,
        p: &ParticlesRef<'_>,
        nb: &NeighborsRef<'_>,
        ctx: &ErosionContextC,
        changes: &mut Vec<ErosionChange>,
    ) -> Result<(), String> {
        let area = ctx.spacing * ctx.spacing;
        for b in 0..p.len() {
            let left = p.sediment[b];
            if p.phase[b] != PHASE_SOLID || left <= 0.0 {
                continue;
            }
            let (mut m, mut mu, mut fastest) = (0.0f32, 0.0f32, None::<(u32, f32)>);
            for &j in nb.of(b) {
                let ju = j as usize;
                if p.phase[ju] != PHASE_FLUID {
                    continue;
                }
                let speed = norm(p.velocity[ju]);
                m += p.mass[ju];
                mu += p.mass[ju] * speed;
                if fastest.is_none_or(|(_, s)| speed > s) {
                    fastest = Some((j, speed));
                }
            }
            let Some((to, _)) = fastest else { continue };
            let traction = norm(p.traction[b]);
            if traction / area <= self.critical_stress {
                continue;
            }
            let spent = (self.k * traction * (mu / m) * ctx.dt).min(left);
            if spent.is_nan() || spent <= 0.0 {
                continue;
            }
            let change = if spent >= left {
                ErosionChange {
                    particle: b as u32,
                    kind: EROSION_DETACH,
                    other: 0,
                    amount: 0.0,
                }
            } else if self.suspend && spent < p.mass[b] {
                ErosionChange {
                    particle: b as u32,
                    kind: EROSION_SUSPEND,
                    other: to,
                    amount: spent,
                }
            } else {
                ErosionChange {
                    particle: b as u32,
                    kind: EROSION_WEAR,
                    other: 0,
                    amount: spent,
                }
            };
            changes.push(change);
        }
        Ok(())
    }
}

declare_plugin! {
    name: "abrasion",
    erosion_models: [Abrasion],
}
