//! Running one variant: time per phase (median over repeats) and its end state.

use crate::metrics::density_error;
use crate::simulation::initial_world;
use spherode_core::{Phase, PhaseTimes, Pipeline, Registry, Solver, World};
use spherode_sph::CpuSolver;
use std::sync::atomic::{AtomicBool, Ordering};

/// One row of the comparison.
#[derive(Debug, Clone, serde::Serialize)]
pub struct VariantResult {
    /// The variant's values, joined.
    pub label: String,
    /// Particles simulated (walls included).
    pub particles: usize,
    /// Steps per repeat.
    pub steps: u64,
    /// Median ms per step, per phase.
    pub ms: PhaseTimes,
    /// Particle-steps per second from the median total.
    pub particle_steps_per_s: f64,
    /// Simulated time reached (s).
    pub sim_time: f64,
    /// Mean |ρ−ρ0|/ρ0 of the fluid at the end.
    pub density_error: f32,
    /// Kinetic energy at the end (J).
    pub kinetic_energy: f64,
    /// Fluid centre of mass at the end (m).
    pub center_of_mass: [f32; 3],
    /// Dam-break surge front Z = x/a and dimensionless time T, when the scene is one.
    pub dam_break: Option<DamBreak>,
}

/// Dam-break front at the end of a run, with the Martin–Moyce value at the same T.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct DamBreak {
    /// T = t·√(2g/a).
    pub t: f64,
    /// Z = front / a.
    pub z: f64,
    /// Martin & Moyce (1952) Z at this T, when T lies inside the data.
    pub reference_z: Option<f64>,
}

/// Runs `p` for `steps` steps `repeat` times; `None` when interrupted.
pub fn measure(
    p: &Pipeline,
    reg: &Registry,
    label: &str,
    steps: u64,
    repeat: u32,
    interrupted: &AtomicBool,
) -> anyhow::Result<Option<VariantResult>> {
    let mut per_repeat: Vec<PhaseTimes> = Vec::new();
    let mut end: Option<World> = None;
    for _ in 0..repeat.max(1) {
        let mut world = initial_world(p)?;
        let mut solver = CpuSolver::new(p, reg, &world)?;
        let mut sum = PhaseTimes::default();
        for _ in 0..steps {
            if interrupted.load(Ordering::SeqCst) {
                return Ok(None);
            }
            let s = solver.step(&mut world)?;
            sum.accumulate(&s.times);
        }
        let n = steps.max(1) as f64;
        per_repeat.push(PhaseTimes {
            neighbors: sum.neighbors / n,
            density: sum.density / n,
            forces: sum.forces / n,
            integrate: sum.integrate / n,
            erosion: sum.erosion / n,
        });
        end.get_or_insert(world);
    }
    let world = end.expect("at least one repeat");
    let ms = PhaseTimes {
        neighbors: median(per_repeat.iter().map(|t| t.neighbors)),
        density: median(per_repeat.iter().map(|t| t.density)),
        forces: median(per_repeat.iter().map(|t| t.forces)),
        integrate: median(per_repeat.iter().map(|t| t.integrate)),
        erosion: median(per_repeat.iter().map(|t| t.erosion)),
    };
    let total = median(per_repeat.iter().map(|t| t.total()));
    let n = world.particles.len();
    Ok(Some(VariantResult {
        label: label.to_string(),
        particles: n,
        steps,
        ms,
        particle_steps_per_s: if total > 0.0 { n as f64 / (total * 1e-3) } else { 0.0 },
        sim_time: world.time,
        density_error: density_error(&world.particles, p.sph.rest_density),
        kinetic_energy: world.particles.kinetic_energy(),
        center_of_mass: fluid_center(&world),
        dam_break: dam_break(p, &world),
    }))
}

fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        0.0
    } else if v.len() % 2 == 1 {
        v[v.len() / 2]
    } else {
        0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
    }
}

fn fluid_center(w: &World) -> [f32; 3] {
    let p = &w.particles;
    let (mut c, mut m) = (glam::DVec3::ZERO, 0.0f64);
    for i in 0..p.len() {
        if p.phase[i] == Phase::Fluid {
            c += p.position[i].as_dvec3() * p.mass[i] as f64;
            m += p.mass[i] as f64;
        }
    }
    let c = if m > 0.0 { c / m } else { c };
    [c.x as f32, c.y as f32, c.z as f32]
}

/// A scene is a dam break when its one fluid block stands against the domain's back wall.
fn dam_break(p: &Pipeline, w: &World) -> Option<DamBreak> {
    let [block] = p.scene.fluid.as_slice() else { return None };
    let x0 = p.scene.domain.min.x;
    if (block.min.x - x0).abs() > p.scene.spacing {
        return None;
    }
    let a = (block.max.x - x0) as f64;
    let g = p.sph.gravity.length() as f64;
    if a <= 0.0 || g <= 0.0 {
        return None;
    }
    let parts = &w.particles;
    let front = (0..parts.len())
        .filter(|&i| parts.phase[i] == Phase::Fluid)
        .map(|i| parts.position[i].x)
        .fold(f32::NEG_INFINITY, f32::max) as f64;
    let t = w.time * (2.0 * g / a).sqrt();
    Some(DamBreak { t, z: (front - x0 as f64) / a, reference_z: reference_z(t) })
}

/// Martin & Moyce (1952), the a = 2.25 in series, linearly interpolated; shipped in `data/`.
fn reference_z(t: f64) -> Option<f64> {
    const CSV: &str = include_str!("../../../../data/martin_moyce_1952.csv");
    let pts: Vec<(f64, f64)> = CSV
        .lines()
        .filter(|l| l.starts_with("a_2.25in,"))
        .filter_map(|l| {
            let mut f = l.split(',').skip(1).map(|x| x.trim().parse::<f64>());
            Some((f.next()?.ok()?, f.next()?.ok()?))
        })
        .collect();
    pts.windows(2).find(|w| w[0].0 <= t && t <= w[1].0).map(|w| {
        let s = (t - w[0].0) / (w[1].0 - w[0].0);
        w[0].1 + s * (w[1].1 - w[0].1)
    })
}
