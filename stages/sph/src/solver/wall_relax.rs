//! Walls that change gently when erosion changes them.
//!
//! A solid particle's Akinci weight ψ = ρ0/Σ W over its static neighbours depends on those
//! neighbours: when erosion detaches one, the ψ of those left grows (each stands in for more
//! wall), and a grain deposited on the bed becomes wall where water may already be. Applied
//! at once, either jump raises the density the water beside it sees by a tenth of ρ0 or more
//! within one step, and a stiff equation of state turns that into a blast (water flung at
//! 20–30 m/s off an eroding solid). So ψ relaxes to its new value over [`PSI_RELAX_TIME`]:
//! the water has time to move aside, and the walls still end at Akinci's weights.
//!
//! The target lives in `Particles::psi_target` (empty when nothing relaxes), so it is
//! reordered with the particles and saved in checkpoints: a resumed run relaxes exactly as
//! an uninterrupted one.

use spherode_core::{Particles, Phase};

/// Time constant (s) over which ψ reaches a changed wall's value (e-folding).
pub const PSI_RELAX_TIME: f32 = 0.01;

/// Moves every ψ toward its target for a step of `dt`; ends the relaxation (empties the
/// target) when all are within a millionth of their targets.
pub(crate) fn relax(p: &mut Particles, dt: f32) {
    if p.psi_target.len() != p.len() {
        p.psi_target.clear();
        return;
    }
    let keep = (-dt / PSI_RELAX_TIME).exp();
    let mut left = false;
    for (psi, &t) in p.psi.iter_mut().zip(&p.psi_target) {
        let d = *psi - t;
        if d.abs() <= (1e-6 * t.abs()).max(1e-12) {
            *psi = t;
        } else {
            *psi = t + d * keep;
            left = true;
        }
    }
    if !left {
        p.psi_target.clear();
    }
}

/// Sets every ψ to its target at once.
pub(crate) fn finish(p: &mut Particles) {
    if p.psi_target.len() == p.len() {
        let target = std::mem::take(&mut p.psi_target);
        p.psi.copy_from_slice(&target);
    }
    p.psi_target.clear();
}

/// Zeroes the ψ of grains that `before` (the phases before an erosion update) had as
/// sediment and that are solid now: a deposited grain grows into the wall from nothing.
pub(crate) fn zero_deposited(p: &mut Particles, before: &[Phase]) {
    for (i, was) in before.iter().enumerate() {
        if *was == Phase::Sediment && p.phase[i] == Phase::Solid {
            p.psi[i] = 0.0;
        }
    }
}
