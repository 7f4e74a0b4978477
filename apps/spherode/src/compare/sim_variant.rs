//! A simulation variant: time per phase (median over repeats) and its end state.

use super::{CompareArgs, Measured, VariantResult};
use spherode_core::{Frame, Image, PhaseTimes, Pipeline, Registry, World};
use spherode_run::dam_break::{reference_z, DamColumn};
use spherode_run::metrics::fluid_center_of_mass;
use spherode_run::Simulation;
use std::sync::atomic::{AtomicBool, Ordering};

/// What a simulation variant measured.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// Particles simulated (walls included).
    pub particles: usize,
    /// Steps per repeat (of the first; `--duration` lets it differ between variants).
    pub steps: u64,
    /// Wall seconds the steps took per simulated second (median over repeats).
    pub wall_per_sim: f64,
    /// Median ms per step, per phase.
    pub ms: PhaseTimes,
    /// Median total ms per step.
    pub ms_total: f64,
    /// Simulated time reached (s).
    pub sim_time: f64,
    /// Mean |ρ−ρ0|/ρ0 of the fluid at the end.
    pub density_error: f32,
    /// Compression at the end as the literature reports it: mean and max over the fluid of
    /// max(ρ/ρ0 − 1, 0).
    pub compression: (f32, f32),
    /// Pressure-solver iterations per step, mean over the first repeat: the density solve
    /// and the divergence solve (0 for WCSPH).
    pub iterations: (f64, f64),
    /// Kinetic energy at the end (J).
    pub kinetic_energy: f64,
    /// Fluid centre of mass at the end (m).
    pub center_of_mass: [f64; 3],
    /// Dam-break surge front, when the scene is one.
    pub dam_break: Option<DamBreak>,
    /// (time, value) during the first repeat: front Z against T for a dam break, kinetic
    /// energy against time otherwise.
    pub series: Vec<(f64, f64)>,
    /// What `series` holds, for the plot's axis.
    pub series_name: &'static str,
}

/// Dam-break front at the end of a run, with the Martin–Moyce value at the same T.
#[derive(Debug, Clone, Copy)]
pub struct DamBreak {
    /// T = t·√(2g/a).
    pub t: f64,
    /// Z = front / a.
    pub z: f64,
    /// Martin & Moyce (1952) Z at this T, when T lies inside the data.
    pub reference_z: Option<f64>,
}

/// Runs `p` for `args.steps` steps (or to `args.duration` simulated seconds) `args.repeat`
/// times, as `spherode run` would but writing nothing; `None` when interrupted.
pub fn measure(
    p: &Pipeline,
    reg: &Registry,
    label: &str,
    args: &CompareArgs,
    interrupted: &AtomicBool,
) -> anyhow::Result<Option<VariantResult>> {
    let mut per_repeat: Vec<PhaseTimes> = Vec::new();
    let mut wall_per_sim = Vec::new();
    let mut end: Option<(spherode_run::Row, World)> = None;
    let mut series = Vec::new();
    let mut iterations = (0u64, 0u64);
    let mut first_steps = 0u64;
    let column = DamColumn::of(p);
    // About a hundred points of the series, by step count or by simulated time.
    let record_every = (args.steps / 100).max(1);
    let record_dt = args.duration.map(|d| d / 100.0);
    for r in 0..args.repeat.max(1) {
        let mut sim = Simulation::without_outputs(p.clone(), reg)?;
        sim.start()?;
        let start = sim.world.time;
        let mut sum = PhaseTimes::default();
        let mut s = 0u64;
        let mut next_record = start;
        let more = |sim: &Simulation, s: u64| match args.duration {
            Some(d) => sim.world.time - start < d,
            None => s < args.steps,
        };
        while more(&sim, s) {
            if interrupted.load(Ordering::SeqCst) {
                return Ok(None);
            }
            let record = match record_dt {
                Some(_) => sim.world.time >= next_record,
                None => s.is_multiple_of(record_every),
            };
            let stats = sim.step()?;
            sum.accumulate(&stats.times);
            if r == 0 {
                iterations.0 += u64::from(stats.pressure_iterations);
                iterations.1 += u64::from(stats.divergence_iterations);
            }
            if r == 0 && record {
                next_record += record_dt.unwrap_or(0.0);
                sim.sync()?;
                series.push(match &column {
                    Some(c) => c.point(&sim.world),
                    None => (sim.world.time, sim.measure().kinetic_energy),
                });
            }
            s += 1;
        }
        if r == 0 {
            first_steps = s;
        }
        let simulated = sim.world.time - start;
        wall_per_sim.push(sum.total() * 1e-3 / simulated.max(1e-300));
        let n = s.max(1) as f64;
        per_repeat.push(PhaseTimes {
            neighbors: sum.neighbors / n,
            density: sum.density / n,
            forces: sum.forces / n,
            pressure: sum.pressure / n,
            integrate: sum.integrate / n,
            erosion: sum.erosion / n,
        });
        sim.sync()?;
        if end.is_none() {
            end = Some((sim.measure(), sim.world));
        }
    }
    let (row, world) = end.expect("at least one repeat");
    let ms = PhaseTimes {
        neighbors: median(per_repeat.iter().map(|t| t.neighbors)),
        density: median(per_repeat.iter().map(|t| t.density)),
        forces: median(per_repeat.iter().map(|t| t.forces)),
        pressure: median(per_repeat.iter().map(|t| t.pressure)),
        integrate: median(per_repeat.iter().map(|t| t.integrate)),
        erosion: median(per_repeat.iter().map(|t| t.erosion)),
    };
    let image = match &p.render {
        Some(settings) => Some(render_end(p, reg, settings, &world)?),
        None => None,
    };
    let dam_break = column.as_ref().map(|c| {
        let (t, z) = c.point(&world);
        DamBreak {
            t,
            z,
            reference_z: reference_z(t),
        }
    });
    Ok(Some(VariantResult {
        label: label.to_string(),
        image,
        measured: Measured::Sim(SimResult {
            particles: world.particles.len(),
            steps: first_steps,
            wall_per_sim: median(wall_per_sim.into_iter()),
            ms,
            ms_total: median(per_repeat.iter().map(|t| t.total())),
            sim_time: world.time,
            density_error: row.density_error,
            compression: (row.compression_mean, row.compression_max),
            iterations: {
                let n = first_steps.max(1) as f64;
                (iterations.0 as f64 / n, iterations.1 as f64 / n)
            },
            kinetic_energy: row.kinetic_energy,
            center_of_mass: fluid_center_of_mass(&world.particles).to_array(),
            dam_break,
            series,
            series_name: if column.is_some() {
                "surge front Z = x/a against T"
            } else {
                "kinetic energy (J) against t (s)"
            },
        }),
    }))
}

fn render_end(
    p: &Pipeline,
    reg: &Registry,
    settings: &spherode_core::pipeline::RenderSettings,
    world: &World,
) -> anyhow::Result<Image> {
    let (mut renderer, _) = spherode_render::renderer_with_fallback(reg, &settings.renderer)?;
    let frame = Frame {
        index: 0,
        time: world.time,
        steps: world.step,
        particles: &world.particles,
        spacing: p.scene.spacing,
    };
    let camera = spherode_render::camera_for(settings, &p.scene.domain);
    let splats = spherode_render::splats_from_frame_facing(&frame, settings, camera.eye);
    Ok(renderer.render(&splats, &camera, &settings.lighting)?)
}

/// The median of some values (0 for none).
pub fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}
