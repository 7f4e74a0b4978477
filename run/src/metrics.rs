//! `metrics.csv`: one row per output frame, the numbers a user plots after a run, and the
//! measurements behind them as pure functions over [`Particles`], so a test, a comparison
//! and a run all judge a state by the same formula.

use glam::{DVec3, Vec3};
use spherode_core::{Particles, Phase, World};
use std::fmt::Write as _;

/// The header of `metrics.csv`; new columns go at the end so older scripts keep their indices.
pub const HEADER: &str = "frame,time,steps,dt,n_fluid,n_solid,n_sediment,kinetic_energy,max_speed,density_error,ms_per_step,eroded_mass_fraction,deposited_mass,total_mass,potential_energy,total_energy,compression_mean,compression_max,pressure_iterations,divergence_iterations,divergence_error";

/// Everything in one metrics row.
///
/// `serde(default)` lets checkpoints written before a column existed still resume.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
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
    /// Kinetic energy of the dynamic particles (J).
    pub kinetic_energy: f64,
    /// Top speed (m/s).
    pub max_speed: f32,
    /// Mean relative density deviation of the fluid (see [`density_error`]).
    pub density_error: f32,
    /// Wall-clock ms per step since the previous frame.
    pub ms_per_step: f64,
    /// Mass eroded so far over the initial solid mass.
    pub eroded_mass_fraction: f64,
    /// Mass deposited so far (kg).
    pub deposited_mass: f64,
    /// Total mass, conserved through erosion (kg).
    pub total_mass: f64,
    /// Gravitational potential energy of the dynamic particles (J, zero at the origin).
    pub potential_energy: f64,
    /// Kinetic plus potential energy (J): without inflow it may only fall, so a rise flags
    /// a solver that creates energy.
    pub total_energy: f64,
    /// Mean over the fluid of max(ρ/ρ0 − 1, 0) (see [`compression`]).
    pub compression_mean: f32,
    /// Largest max(ρ/ρ0 − 1, 0) over the fluid.
    pub compression_max: f32,
    /// An implicit pressure solver's density-solve iterations per step since the previous
    /// frame (0 for WCSPH).
    pub pressure_iterations: f32,
    /// Its divergence-solve iterations per step since the previous frame.
    pub divergence_iterations: f32,
    /// The largest divergence error a step left since the previous frame (see
    /// `StepStats::divergence_error`).
    pub divergence_error: f32,
}

impl Row {
    /// The columns that follow from the state alone (clock, counts, energies, density);
    /// the run fills in what needs its history (frame number, timing, erosion totals).
    pub fn measure(world: &World, rest_density: f32, gravity: Vec3) -> Row {
        let p = &world.particles;
        let kinetic_energy = p.kinetic_energy();
        let potential_energy = potential_energy(p, gravity);
        let c = compression(p, rest_density);
        Row {
            time: world.time,
            steps: world.step,
            dt: world.dt,
            n_fluid: p.count(Phase::Fluid),
            n_solid: p.count(Phase::Solid),
            n_sediment: p.count(Phase::Sediment),
            kinetic_energy,
            max_speed: p.max_speed(),
            density_error: density_error(p, rest_density),
            total_mass: p.total_mass(),
            potential_energy,
            total_energy: kinetic_energy + potential_energy,
            compression_mean: c.mean,
            compression_max: c.max,
            ..Row::default()
        }
    }

    /// The row as CSV (no newline), in the order of [`HEADER`].
    pub fn csv(&self) -> String {
        let mut s = String::new();
        let _ = write!(
            s,
            "{},{:.6},{},{:.3e},{},{},{},{:.6e},{:.5},{:.5},{:.4},{:.6},{:.6e},{:.9e},{:.6e},{:.6e},{:.6},{:.6},{:.2},{:.2},{:.3e}",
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
            self.total_mass,
            self.potential_energy,
            self.total_energy,
            self.compression_mean,
            self.compression_max,
            self.pressure_iterations,
            self.divergence_iterations,
            self.divergence_error,
        );
        s
    }
}

/// `metrics.csv` for `rows`, header included.
pub fn csv(rows: &[Row]) -> String {
    let mut text = String::from(HEADER);
    text.push('\n');
    for r in rows {
        text.push_str(&r.csv());
        text.push('\n');
    }
    text
}

/// Mean |ρ − ρ0| / ρ0 over fluid particles: how incompressible the run stayed. It counts
/// the thinned free surface as error too; [`compression`] does not.
pub fn density_error(p: &Particles, rest_density: f32) -> f32 {
    let (mut sum, mut n) = (0.0f64, 0usize);
    for i in fluid(p) {
        sum += ((p.density[i] - rest_density) / rest_density).abs() as f64;
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        (sum / n as f64) as f32
    }
}

/// How far the fluid is squeezed beyond its rest density.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Compression {
    /// Mean of max(ρ/ρ0 − 1, 0) over fluid particles.
    pub mean: f32,
    /// Largest max(ρ/ρ0 − 1, 0) over fluid particles.
    pub max: f32,
}

/// Compression of the fluid, max(ρ/ρ0 − 1, 0): the weakly compressible solver's promise is
/// that it stays near 1 %, and unlike [`density_error`] the under-dense free surface, which
/// no pressure can fix, does not hide or inflate it. Zero for no fluid.
pub fn compression(p: &Particles, rest_density: f32) -> Compression {
    let (mut sum, mut max, mut n) = (0.0f64, 0.0f32, 0usize);
    for i in fluid(p) {
        let c = (p.density[i] / rest_density - 1.0).max(0.0);
        sum += c as f64;
        max = max.max(c);
        n += 1;
    }
    Compression {
        mean: if n == 0 { 0.0 } else { (sum / n as f64) as f32 },
        max,
    }
}

/// Gravitational potential energy Σ −m g·x of the dynamic particles (J), zero at the
/// origin; with [`Particles::kinetic_energy`] it makes the energy balance of a run.
pub fn potential_energy(p: &Particles, gravity: Vec3) -> f64 {
    spherode_sph::validation::potential_energy(p, gravity)
}

/// Mass-weighted centre of the fluid (m): where the fluid went, comparable across variants
/// whose particles differ one by one. The origin for no fluid.
pub fn fluid_center_of_mass(p: &Particles) -> DVec3 {
    let (mut c, mut m) = (DVec3::ZERO, 0.0f64);
    for i in fluid(p) {
        c += p.position[i].as_dvec3() * p.mass[i] as f64;
        m += p.mass[i] as f64;
    }
    if m > 0.0 {
        c / m
    } else {
        c
    }
}

fn fluid(p: &Particles) -> impl Iterator<Item = usize> + '_ {
    (0..p.len()).filter(|&i| p.phase[i] == Phase::Fluid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;

    fn two_fluid_one_wall() -> Particles {
        let mut p = Particles::default();
        for (y, rho, phase) in [
            (1.0, 1100.0, Phase::Fluid),
            (3.0, 950.0, Phase::Fluid),
            (5.0, 2000.0, Phase::Boundary),
        ] {
            p.push(Vec3A::new(0.0, y, 0.0), Vec3A::ZERO, 2.0, phase);
            *p.density.last_mut().unwrap() = rho;
        }
        p
    }

    #[test]
    fn compression_counts_only_squeezed_fluid() {
        let p = two_fluid_one_wall();
        let c = compression(&p, 1000.0);
        assert!((c.max - 0.1).abs() < 1e-6);
        assert!((c.mean - 0.05).abs() < 1e-6);
        assert!((density_error(&p, 1000.0) - 0.075).abs() < 1e-6);
    }

    #[test]
    fn potential_energy_is_m_g_h_of_dynamic_particles() {
        let p = two_fluid_one_wall();
        let e = potential_energy(&p, Vec3::new(0.0, -10.0, 0.0));
        assert!((e - (2.0 * 10.0 * 1.0 + 2.0 * 10.0 * 3.0)).abs() < 1e-9);
    }

    #[test]
    fn header_and_row_have_the_same_columns() {
        let cols = HEADER.split(',').count();
        assert_eq!(Row::default().csv().split(',').count(), cols);
    }
}
