//! A simulation variant: time per phase (median over repeats) and its end state.

use super::{CompareArgs, Measured, VariantResult};
use crate::metrics::density_error;
use crate::simulation::{create_solver, initial_world};
use spherode_core::{Frame, Image, Phase, PhaseTimes, Pipeline, Registry, World};
use std::sync::atomic::{AtomicBool, Ordering};

/// What a simulation variant measured.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// Particles simulated (walls included).
    pub particles: usize,
    /// Steps per repeat.
    pub steps: u64,
    /// Median ms per step, per phase.
    pub ms: PhaseTimes,
    /// Median total ms per step.
    pub ms_total: f64,
    /// Simulated time reached (s).
    pub sim_time: f64,
    /// Mean |ρ−ρ0|/ρ0 of the fluid at the end.
    pub density_error: f32,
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

/// Runs `p` for `args.steps` steps `args.repeat` times; `None` when interrupted.
pub fn measure(
    p: &Pipeline,
    reg: &Registry,
    label: &str,
    args: &CompareArgs,
    interrupted: &AtomicBool,
) -> anyhow::Result<Option<VariantResult>> {
    let mut per_repeat: Vec<PhaseTimes> = Vec::new();
    let mut end: Option<World> = None;
    let mut series = Vec::new();
    let column = DamColumn::of(p);
    let record_every = (args.steps / 100).max(1);
    for r in 0..args.repeat.max(1) {
        let mut world = initial_world(p)?;
        let mut solver = create_solver(p, reg, &mut world)?;
        let mut sum = PhaseTimes::default();
        for s in 0..args.steps {
            if interrupted.load(Ordering::SeqCst) {
                return Ok(None);
            }
            let stats = solver.step(&mut world)?;
            sum.accumulate(&stats.times);
            if r == 0 && s % record_every == 0 {
                solver.sync(&mut world)?;
                series.push(match &column {
                    Some(c) => c.point(&world),
                    None => (world.time, world.particles.kinetic_energy()),
                });
            }
        }
        let n = args.steps.max(1) as f64;
        per_repeat.push(PhaseTimes {
            neighbors: sum.neighbors / n,
            density: sum.density / n,
            forces: sum.forces / n,
            integrate: sum.integrate / n,
            erosion: sum.erosion / n,
        });
        solver.sync(&mut world)?;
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
            steps: args.steps,
            ms,
            ms_total: median(per_repeat.iter().map(|t| t.total())),
            sim_time: world.time,
            density_error: density_error(&world.particles, p.sph.rest_density),
            kinetic_energy: world.particles.kinetic_energy(),
            center_of_mass: fluid_center(&world),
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

fn fluid_center(w: &World) -> [f64; 3] {
    let p = &w.particles;
    let (mut c, mut m) = (glam::DVec3::ZERO, 0.0f64);
    for i in 0..p.len() {
        if p.phase[i] == Phase::Fluid {
            c += p.position[i].as_dvec3() * p.mass[i] as f64;
            m += p.mass[i] as f64;
        }
    }
    let c = if m > 0.0 { c / m } else { c };
    [c.x, c.y, c.z]
}

/// A dam-break column: the scene's one fluid block standing against the back wall.
struct DamColumn {
    x0: f64,
    a: f64,
    time_scale: f64,
}

impl DamColumn {
    fn of(p: &Pipeline) -> Option<DamColumn> {
        let [block] = p.scene.fluid.as_slice() else {
            return None;
        };
        let x0 = p.scene.domain.min.x as f64;
        let g = p.sph.gravity.length() as f64;
        let a = block.max.x as f64 - x0;
        let against_wall = (block.min.x as f64 - x0).abs() <= p.scene.spacing as f64;
        (against_wall && a > 0.0 && g > 0.0 && p.scene.solids.is_empty()).then(|| DamColumn {
            x0,
            a,
            time_scale: (2.0 * g / a).sqrt(),
        })
    }

    /// (T, Z) now.
    fn point(&self, w: &World) -> (f64, f64) {
        let p = &w.particles;
        let front = (0..p.len())
            .filter(|&i| p.phase[i] == Phase::Fluid)
            .map(|i| p.position[i].x as f64)
            .fold(f64::NEG_INFINITY, f64::max);
        (w.time * self.time_scale, (front - self.x0) / self.a)
    }
}

/// The Martin & Moyce (1952) measurements, a = 2.25 in series, as (T, Z).
pub fn martin_moyce() -> Vec<(f64, f64)> {
    const CSV: &str = include_str!("../../../../data/martin_moyce_1952.csv");
    CSV.lines()
        .filter(|l| l.starts_with("a_2.25in,"))
        .filter_map(|l| {
            let mut f = l.split(',').skip(1).map(|x| x.trim().parse::<f64>());
            Some((f.next()?.ok()?, f.next()?.ok()?))
        })
        .collect()
}

/// Martin & Moyce's Z at `t`, linearly interpolated, when `t` lies inside the data.
fn reference_z(t: f64) -> Option<f64> {
    martin_moyce()
        .windows(2)
        .find(|w| w[0].0 <= t && t <= w[1].0)
        .map(|w| {
            let s = (t - w[0].0) / (w[1].0 - w[0].0);
            w[0].1 + s * (w[1].1 - w[0].1)
        })
}
