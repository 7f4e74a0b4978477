//! Runs a pipeline on the CPU solver and prints a line per output frame: a quick way to
//! watch a validation scene without the full app.
//!
//! `cargo run --release -p spherode-sph --example sph_run -- pipelines/dam_break.ron [max_steps]`

use spherode_core::pipeline::load_pipeline;
use spherode_core::{Registry, Solver};
use spherode_sph::validation::{front_position, mean_pressure_in_band, surface_height};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: sph_run PIPELINE.ron [max_steps]")?;
    let max_steps: u64 = args
        .get(2)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(u64::MAX);
    let p = load_pipeline(path.as_ref())?;
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[])?;
    println!(
        "particles {}  c = {:.2} m/s  h = {}",
        world.particles.len(),
        solver.speed_of_sound(),
        solver.h()
    );
    let frame_dt = 1.0 / p.run.fps;
    let mut next = 0.0;
    let t0 = std::time::Instant::now();
    let mut phases = spherode_core::PhaseTimes::default();
    while world.time < p.run.duration && world.step < max_steps {
        let s = solver.step(&mut world)?;
        phases.accumulate(&s.times);
        if world.time >= next {
            next += frame_dt;
            let s_ = p.scene.spacing;
            let floor = p.scene.domain.min.y;
            println!(
                "t={:.4} step={} dt={:.2e} it={}/{} vmax={:.5} derr={:.4} E={:.6e} front={:.4} top={:.4} p_bottom={:.1} ms/step={:.2}",
                world.time,
                world.step,
                s.dt,
                s.pressure_iterations,
                s.divergence_iterations,
                s.max_speed,
                s.density_error,
                spherode_sph::validation::mechanical_energy(&world, p.sph.gravity),
                front_position(&world, solver.h()),
                surface_height(&world),
                mean_pressure_in_band(&world, floor, floor + s_).unwrap_or(0.0),
                s.times.total()
            );
            if std::env::var("FAST").is_ok() {
                let pp = &world.particles;
                let i = (0..pp.len())
                    .filter(|&i| pp.phase[i].is_dynamic())
                    .max_by(|&a, &b| pp.velocity[a].length().total_cmp(&pp.velocity[b].length()))
                    .unwrap();
                println!(
                    "   fastest {i}: x={} v={} rho={} p={}",
                    pp.position[i], pp.velocity[i], pp.density[i], pp.pressure[i]
                );
            }
        }
    }
    let per = |x: f64| x / world.step.max(1) as f64;
    println!(
        "{} steps in {:.2} s; ms per step: neighbors {:.2}, density {:.2}, forces {:.2}, pressure solve {:.2}, integrate {:.2}, erosion {:.2}",
        world.step,
        t0.elapsed().as_secs_f64(),
        per(phases.neighbors),
        per(phases.density),
        per(phases.forces),
        per(phases.pressure),
        per(phases.integrate),
        per(phases.erosion)
    );
    // Pressure profile of the interior (two spacings away from the side walls).
    let (s_, d) = (p.scene.spacing, p.scene.domain);
    let pp = &world.particles;
    for layer in 0..((surface_height(&world) - d.min.y) / s_).ceil() as usize {
        let (y0, y1) = (
            d.min.y + layer as f32 * s_,
            d.min.y + (layer + 1) as f32 * s_,
        );
        let (mut sum, mut n, mut ys) = (0.0f64, 0, 0.0f64);
        for i in 0..pp.len() {
            let x = pp.position[i];
            let inner = x.x > d.min.x + 2.0 * s_
                && x.x < d.max.x - 2.0 * s_
                && x.z > d.min.z + 2.0 * s_
                && x.z < d.max.z - 2.0 * s_;
            if pp.phase[i] == spherode_core::Phase::Fluid && inner && x.y >= y0 && x.y < y1 {
                sum += pp.pressure[i] as f64;
                ys += x.y as f64;
                n += 1;
            }
        }
        if n > 0 {
            let y = ys / n as f64;
            let top = surface_height(&world) as f64 + 0.5 * s_ as f64;
            let rho_g = p.sph.rest_density as f64 * p.sph.gravity.length() as f64;
            let want = rho_g * (top - y);
            println!(
                "layer {layer}: y={y:.4} p={:.1} want={want:.1} err/ρgH={:+.4} err/want={:+.4} (n={n})",
                sum / n as f64,
                (sum / n as f64 - want) / (rho_g * (top - d.min.y as f64)),
                (sum / n as f64 - want) / want,
            );
        }
    }
    Ok(())
}
