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
//! The target is a function of the static particles alone, which do not move, so a resumed
//! run recomputes it and continues exactly as an uninterrupted one.

use spherode_core::{Particles, Phase};

/// Time constant (s) over which ψ reaches a changed wall's value (e-folding).
pub const PSI_RELAX_TIME: f32 = 0.01;

/// The ψ every static particle is relaxing toward, in particle order.
#[derive(Debug, Default)]
pub(crate) struct WallRelax {
    /// Target ψ per particle.
    pub target: Vec<f32>,
    /// Whether some ψ still differs from its target.
    pub active: bool,
    /// Reused buffer for reordering the target with the particles.
    scratch: Vec<f32>,
}

impl WallRelax {
    /// Moves every ψ toward its target for a step of `dt`; ends the relaxation when all are
    /// within a millionth of their targets.
    pub fn relax(&mut self, p: &mut Particles, dt: f32) {
        if !self.active || self.target.len() != p.len() {
            self.active = false;
            return;
        }
        let keep = (-dt / PSI_RELAX_TIME).exp();
        let mut left = false;
        for (psi, &t) in p.psi.iter_mut().zip(&self.target) {
            let d = *psi - t;
            if d.abs() <= (1e-6 * t.abs()).max(1e-12) {
                *psi = t;
            } else {
                *psi = t + d * keep;
                left = true;
            }
        }
        self.active = left;
    }

    /// Sets every ψ to its target at once.
    pub fn finish(&mut self, p: &mut Particles) {
        if self.active && self.target.len() == p.len() {
            p.psi.copy_from_slice(&self.target);
        }
        self.active = false;
    }

    /// Reorders the target as the particles were (`order[i]` = old index of new particle i).
    pub fn permute(&mut self, order: &[u32]) {
        if !self.active || order.len() != self.target.len() {
            return;
        }
        self.scratch.clear();
        self.scratch
            .extend(order.iter().map(|&o| self.target[o as usize]));
        std::mem::swap(&mut self.target, &mut self.scratch);
    }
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
