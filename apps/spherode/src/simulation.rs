//! One pipeline run in memory: world, solver, exporters, renderer and the frame schedule.
//!
//! `spherode run` drives it with a progress bar and Ctrl-C handling; `compare` uses the same
//! construction so both measure the same thing.

use crate::checkpoint::{self, Checkpoint};
use crate::metrics::{self, Row};
use anyhow::Context;
use spherode_core::atomic_file::write_bytes_atomic;
use spherode_core::pipeline::Backend;
use spherode_core::registry::ExporterKind;
use spherode_core::{
    Exporter, Frame, Lighting, Phase, PhaseTimes, Pipeline, Registry, Renderer, Solver, World,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Builds the initial world: solids sampled from their meshes, fluid blocks, walls.
pub fn initial_world(p: &Pipeline) -> anyhow::Result<World> {
    let mut solids = Vec::with_capacity(p.scene.solids.len());
    for (i, spec) in p.scene.solids.iter().enumerate() {
        let cloud =
            spherode_sampling::place_solid(spec, p.scene.spacing, p.seed.wrapping_add(i as u64))
                .with_context(|| format!("scene.solids[{i}] ({})", spec.mesh.display()))?;
        solids.push(cloud);
    }
    Ok(spherode_sph::build_world(p, &solids)?)
}

/// The solver the pipeline's `sph.backend` names.
///
/// The wgpu solver starts from a world the CPU solver has prepared, so both use the same
/// boundary weights ψ (computed with the pipeline's own density kernel, plugins included).
pub fn create_solver(
    p: &Pipeline,
    reg: &Registry,
    world: &mut World,
) -> anyhow::Result<Box<dyn Solver>> {
    let mut cpu = spherode_sph::CpuSolver::new(p, reg, world)?;
    if world.step == 0 {
        cpu.prepare(world)?;
    }
    Ok(match p.sph.backend {
        Backend::Cpu => Box::new(cpu),
        Backend::Wgpu => Box::new(spherode_gpu::sph::WgpuSolver::new(p, reg, world)?),
    })
}

/// A run with outputs under `out`.
pub struct Simulation {
    /// The resolved pipeline.
    pub pipeline: Pipeline,
    /// The world being advanced.
    pub world: World,
    solver: Box<dyn Solver>,
    exporters: Vec<Box<dyn Exporter>>,
    renderer: Option<Box<dyn Renderer>>,
    /// Name of the renderer actually used (after any fallback).
    pub renderer_name: Option<String>,
    out: PathBuf,
    next_frame: usize,
    eroded_mass: f64,
    deposited_mass: f64,
    initial_solid_mass: f64,
    /// Metrics rows written so far.
    pub rows: Vec<Row>,
    since_frame: (u64, f64),
    /// Time per phase summed over the whole run (ms).
    pub times: PhaseTimes,
    /// Wall-clock seconds spent stepping.
    pub step_seconds: f64,
}

impl Simulation {
    /// Sets up a run; `resume` continues from a checkpoint instead of t = 0.
    pub fn new(
        pipeline: Pipeline,
        reg: &Registry,
        out: &Path,
        resume: Option<Checkpoint>,
    ) -> anyhow::Result<Simulation> {
        let (world, next_frame, eroded, deposited, initial_solid, rows) = match resume {
            Some(c) => (
                c.world,
                c.next_frame,
                c.eroded_mass,
                c.deposited_mass,
                c.initial_solid_mass,
                c.rows,
            ),
            None => {
                let w = initial_world(&pipeline)?;
                let solid: f64 = (0..w.particles.len())
                    .filter(|&i| w.particles.phase[i] == Phase::Solid)
                    .map(|i| w.particles.mass[i] as f64)
                    .sum();
                (w, 0, 0.0, 0.0, solid, Vec::new())
            }
        };
        let mut world = world;
        let solver = create_solver(&pipeline, reg, &mut world)?;
        let mut exporters: Vec<Box<dyn Exporter>> = Vec::new();
        let ex = &pipeline.export;
        let params = ron::from_str::<ron::Value>(&format!(
            "(ascii: {}, skip_boundary: {})",
            ex.ascii, ex.skip_boundary
        ))?;
        if ex.ply {
            exporters.push(reg.create::<ExporterKind>("ply", &params)?);
        }
        if ex.vtk {
            let vtk =
                ron::from_str::<ron::Value>(&format!("(skip_boundary: {})", ex.skip_boundary))?;
            exporters.push(reg.create::<ExporterKind>("vtk", &vtk)?);
        }
        let (renderer, renderer_name) = match &pipeline.render {
            Some(r) => {
                let (renderer, warning) =
                    spherode_render::renderer_with_fallback(reg, &r.renderer)?;
                if let Some(w) = warning {
                    eprintln!("warning: {w}");
                }
                let name = renderer.name().to_string();
                (Some(renderer), Some(name))
            }
            None => (None, None),
        };
        Ok(Simulation {
            pipeline,
            world,
            solver,
            exporters,
            renderer,
            renderer_name,
            out: out.to_path_buf(),
            next_frame,
            eroded_mass: eroded,
            deposited_mass: deposited,
            initial_solid_mass: initial_solid,
            rows,
            since_frame: (0, 0.0),
            times: PhaseTimes::default(),
            step_seconds: 0.0,
        })
    }

    /// Output folder.
    pub fn out_dir(&self) -> &Path {
        &self.out
    }

    /// Simulated time at which frame `k` is due.
    fn frame_time(&self, k: usize) -> f64 {
        k as f64 / self.pipeline.run.fps
    }

    /// True while there is simulated time (and step budget) left.
    pub fn running(&self) -> bool {
        let r = &self.pipeline.run;
        self.world.time < r.duration - 1e-9 && r.max_steps.is_none_or(|m| self.world.step < m)
    }

    /// Writes frame 0 if the run is fresh.
    pub fn start(&mut self) -> anyhow::Result<()> {
        if self.next_frame == 0 {
            self.write_frame()?;
        }
        Ok(())
    }

    /// Takes one solver step and writes a frame when one is due.
    pub fn step(&mut self) -> anyhow::Result<spherode_core::StepStats> {
        let t0 = Instant::now();
        let stats = self.solver.step(&mut self.world)?;
        let secs = t0.elapsed().as_secs_f64();
        self.step_seconds += secs;
        self.times.accumulate(&stats.times);
        self.eroded_mass += stats.eroded_mass;
        self.deposited_mass += stats.deposited_mass;
        self.since_frame.0 += 1;
        self.since_frame.1 += secs;
        if self.world.time + 1e-9 >= self.frame_time(self.next_frame) {
            self.write_frame()?;
        }
        Ok(stats)
    }

    /// Exports, renders and records metrics for the current state as the next frame.
    pub fn write_frame(&mut self) -> anyhow::Result<()> {
        self.solver.sync(&mut self.world)?;
        let k = self.next_frame;
        let p = &self.pipeline;
        let frame = Frame {
            index: k,
            time: self.world.time,
            steps: self.world.step,
            particles: &self.world.particles,
            spacing: p.scene.spacing,
        };
        if k.is_multiple_of(p.export.every as usize) {
            for e in &mut self.exporters {
                e.write(&frame, &self.out)?;
            }
        }
        if let (Some(r), Some(settings)) = (&mut self.renderer, &p.render) {
            let camera = spherode_render::camera_for(settings, &p.scene.domain);
            let splats = spherode_render::splats_from_frame_facing(&frame, settings, camera.eye);
            let lighting: Lighting = settings.lighting;
            let image = r.render(&splats, &camera, &lighting)?;
            let path = self.out.join("frames").join(format!("frame_{k:05}.png"));
            spherode_render::write_png(&path, &image)?;
        }
        let mut row = Row::from_particles(&self.world.particles);
        row.frame = k;
        row.time = self.world.time;
        row.steps = self.world.step;
        row.dt = self.world.dt;
        row.density_error = metrics::density_error(&self.world.particles, p.sph.rest_density);
        row.ms_per_step = if self.since_frame.0 > 0 {
            1e3 * self.since_frame.1 / self.since_frame.0 as f64
        } else {
            0.0
        };
        row.eroded_mass_fraction = if self.initial_solid_mass > 0.0 {
            self.eroded_mass / self.initial_solid_mass
        } else {
            0.0
        };
        row.deposited_mass = self.deposited_mass;
        self.rows.push(row);
        self.since_frame = (0, 0.0);
        self.write_metrics()?;
        self.next_frame += 1;
        let every = p.run.checkpoint_every as usize;
        if every > 0 && self.next_frame.is_multiple_of(every) {
            self.save_checkpoint()?;
        }
        Ok(())
    }

    fn write_metrics(&self) -> anyhow::Result<()> {
        let mut text = String::from(metrics::HEADER);
        text.push('\n');
        for r in &self.rows {
            text.push_str(&r.csv());
            text.push('\n');
        }
        write_bytes_atomic(&self.out.join("metrics.csv"), text.as_bytes())?;
        Ok(())
    }

    /// Saves the whole state so `--resume` continues bit-exactly.
    pub fn save_checkpoint(&mut self) -> anyhow::Result<()> {
        self.solver.sync(&mut self.world)?;
        checkpoint::save(
            &self.out,
            &Checkpoint {
                world: self.world.clone(),
                next_frame: self.next_frame,
                eroded_mass: self.eroded_mass,
                deposited_mass: self.deposited_mass,
                initial_solid_mass: self.initial_solid_mass,
                rows: self.rows.clone(),
            },
        )
    }
}
