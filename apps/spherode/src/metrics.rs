//! `metrics.csv`: one row per output frame, the numbers a user plots after a run.

use spherode_core::{Particles, Phase};
use std::fmt::Write as _;

/// The header of `metrics.csv`.
pub const HEADER: &str = "frame,time,steps,dt,n_fluid,n_solid,n_sediment,kinetic_energy,max_speed,density_error,ms_per_step,eroded_mass_fraction,deposited_mass,total_mass";

/// Everything in one metrics row.
#[derive(Debug, Clone, Copy, Default, serde::Serialize, serde::Deserialize)]
pub struct Row {
    /// Output frame number.
    pub frame: usize,
    /// Simulated time (s).
    pub time: f64,
    /// Steps so far.
    pub steps: u64,
    /// Last time step (s).
    pub dt: f32,
    /// Fluid particles.
    pub n_fluid: usize,
    /// Solid particles.
    pub n_solid: usize,
    /// Sediment particles.
    pub n_sediment: usize,
    /// Kinetic energy (J).
    pub kinetic_energy: f64,
    /// Top speed (m/s).
    pub max_speed: f32,
    /// Mean relative density deviation of the fluid.
    pub density_error: f32,
    /// Wall-clock ms per step since the previous frame.
    pub ms_per_step: f64,
    /// Mass eroded so far over the initial solid mass.
    pub eroded_mass_fraction: f64,
    /// Mass deposited so far (kg).
    pub deposited_mass: f64,
    /// Total mass, conserved through erosion (kg).
    pub total_mass: f64,
}

impl Row {
    /// Fills the particle-derived columns.
    pub fn from_particles(p: &Particles) -> Row {
        Row {
            n_fluid: p.count(Phase::Fluid),
            n_solid: p.count(Phase::Solid),
            n_sediment: p.count(Phase::Sediment),
            kinetic_energy: p.kinetic_energy(),
            max_speed: p.max_speed(),
            total_mass: p.total_mass(),
            ..Row::default()
        }
    }

    /// The row as CSV (no newline).
    pub fn csv(&self) -> String {
        let mut s = String::new();
        let _ = write!(
            s,
            "{},{:.6},{},{:.3e},{},{},{},{:.6e},{:.5},{:.5},{:.4},{:.6},{:.6e},{:.9e}",
            self.frame,
            self.time,
            self.steps,
            self.dt,
            self.n_fluid,
            self.n_solid,
            self.n_sediment,
            self.kinetic_energy,
            self.max_speed,
            self.density_error,
            self.ms_per_step,
            self.eroded_mass_fraction,
            self.deposited_mass,
            self.total_mass
        );
        s
    }
}

/// Mean relative density error of fluid particles: how incompressible the run stayed.
pub fn density_error(p: &Particles, rest_density: f32) -> f32 {
    let (mut sum, mut n) = (0.0f64, 0usize);
    for i in 0..p.len() {
        if p.phase[i] == Phase::Fluid {
            sum += ((p.density[i] - rest_density) / rest_density).abs() as f64;
            n += 1;
        }
    }
    if n == 0 {
        0.0
    } else {
        (sum / n as f64) as f32
    }
}
