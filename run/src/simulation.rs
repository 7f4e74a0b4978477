//! One pipeline run in memory: world, solver, exporters, renderer and the frame schedule.
//!
//! `spherode run` drives it with a progress bar and Ctrl-C; `compare`, `bench sph` and the
//! end-to-end tests build it [without outputs](Simulation::without_outputs), so all of them
//! set up, step and measure a run the same way and differ only in what they write.

use crate::checkpoint::{self, Checkpoint};
use crate::metrics::{self, Row};
use crate::{Error, Result};
use spherode_core::atomic_file::write_bytes_atomic;
use spherode_core::registry::ExporterKind;
use spherode_core::{
    Exporter, Frame, Phase, PhaseTimes, Pipeline, Registry, Renderer, Solver, StepStats, World,
};
use spherode_sph::SphSetup;
use spherode_surface::SurfaceWriter;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// What a run writes, and where; absent for a simulation that only measures.
struct Outputs {
    dir: PathBuf,
    exporters: Vec<Box<dyn Exporter>>,
    /// `export.surface`: a mesh per snapshot frame, under `surface/`.
    surface: Option<SurfaceWriter>,
    renderer: Option<Box<dyn Renderer>>,
}

/// A run: the world, its solver, the frame schedule and the metrics so far.
pub struct Simulation {
    /// The resolved pipeline.
    pub pipeline: Pipeline,
    /// The world being advanced; on a device backend, up to date only after [`Simulation::sync`].
    pub world: World,
    solver: Box<dyn Solver>,
    outputs: Option<Outputs>,
    /// Name of the renderer actually used (after any fallback); `None` without one.
    pub renderer_name: Option<String>,
    /// Why the pipeline's renderer was replaced by the software one, for the caller to show.
    pub renderer_warning: Option<String>,
    next_frame: usize,
    eroded_mass: f64,
    deposited_mass: f64,
    initial_solid_mass: f64,
    /// One metrics row per frame so far (kept in memory with or without outputs).
    pub rows: Vec<Row>,
    since_frame: (u64, f64),
    /// Since the last frame: pressure-solver iterations (density, divergence) and the
    /// largest divergence error a step left.
    solves_since_frame: (u64, u64, f32),
    /// Time per phase summed over every step of this process (ms).
    pub times: PhaseTimes,
    /// Wall-clock seconds spent in solver steps, frames excluded.
    pub step_seconds: f64,
    /// Surface meshes written by this process (`export.surface`).
    pub surface_meshes: usize,
    /// Seconds those meshes took to reconstruct (writing excluded).
    pub surface_seconds: f64,
}

/// How [`Simulation::run`] ended.
#[derive(Debug, Clone, PartialEq)]
pub struct RunEnd {
    /// True when the pipeline's duration (or step budget) was reached; false when the stop
    /// flag was raised first (a checkpoint was saved if the run has outputs).
    pub completed: bool,
    /// Steps taken by this call.
    pub steps: u64,
    /// Wall-clock seconds of this call, frames included.
    pub wall_seconds: f64,
    /// What the video encoder said, when a video was written.
    pub video: Option<String>,
}

impl Simulation {
    /// Sets up a run that writes its outputs (particles, frames, metrics, checkpoints, the
    /// summary and video) under `out`; `resume` continues from a checkpoint instead of t = 0.
    pub fn new(
        pipeline: Pipeline,
        reg: &Registry,
        out: &Path,
        resume: Option<Checkpoint>,
    ) -> Result<Simulation> {
        let mut sim = Simulation::build(pipeline, reg, resume)?;
        let (renderer, renderer_name, renderer_warning) = match &sim.pipeline.render {
            Some(r) => {
                let (renderer, warning) =
                    spherode_render::renderer_with_fallback(reg, &r.renderer)?;
                let name = renderer.name().to_string();
                (Some(renderer), Some(name), warning)
            }
            None => (None, None, None),
        };
        sim.renderer_name = renderer_name;
        sim.renderer_warning = renderer_warning;
        sim.outputs = Some(Outputs {
            dir: out.to_path_buf(),
            exporters: exporters(&sim.pipeline, reg)?,
            surface: match &sim.pipeline.export.surface {
                Some(s) => Some(SurfaceWriter::from_settings(s, reg)?),
                None => None,
            },
            renderer,
        });
        Ok(sim)
    }

    /// The same run from t = 0 with nothing written: frames are still scheduled (a device
    /// backend still syncs, metrics rows are still kept in memory), so what a comparison or a
    /// benchmark times is what `spherode run` would.
    pub fn without_outputs(pipeline: Pipeline, reg: &Registry) -> Result<Simulation> {
        Simulation::build(pipeline, reg, None)
    }

    fn build(pipeline: Pipeline, reg: &Registry, resume: Option<Checkpoint>) -> Result<Simulation> {
        let setup = SphSetup::resolve(&pipeline, reg)?;
        // Refused settings (and a scene too large for the device) stop here, before the
        // world is built.
        spherode_sph::check_backend(&setup, reg)?;
        let c = match resume {
            Some(c) => c,
            None => {
                let world = crate::initial_world(&setup)?;
                let p = &world.particles;
                let initial_solid_mass = (0..p.len())
                    .filter(|&i| p.phase[i] == Phase::Solid)
                    .map(|i| p.mass[i] as f64)
                    .sum();
                Checkpoint {
                    world,
                    next_frame: 0,
                    eroded_mass: 0.0,
                    deposited_mass: 0.0,
                    initial_solid_mass,
                    rows: Vec::new(),
                    pipeline_hash: None,
                }
            }
        };
        let mut world = c.world;
        let solver = crate::create_solver(setup, reg, &mut world)?;
        Ok(Simulation {
            pipeline,
            world,
            solver,
            outputs: None,
            renderer_name: None,
            renderer_warning: None,
            next_frame: c.next_frame,
            eroded_mass: c.eroded_mass,
            deposited_mass: c.deposited_mass,
            initial_solid_mass: c.initial_solid_mass,
            rows: c.rows,
            since_frame: (0, 0.0),
            solves_since_frame: (0, 0, 0.0),
            times: PhaseTimes::default(),
            step_seconds: 0.0,
            surface_meshes: 0,
            surface_seconds: 0.0,
        })
    }

    /// The output folder; `None` for a simulation without outputs.
    pub fn out_dir(&self) -> Option<&Path> {
        self.outputs.as_ref().map(|o| o.dir.as_path())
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

    /// Records frame 0 if the run is fresh (a resumed run has it already).
    pub fn start(&mut self) -> Result<()> {
        if self.next_frame == 0 {
            self.frame()?;
        }
        Ok(())
    }

    /// Takes one solver step and records a frame when one is due.
    pub fn step(&mut self) -> Result<StepStats> {
        let t0 = Instant::now();
        let stats = self.solver.step(&mut self.world)?;
        let secs = t0.elapsed().as_secs_f64();
        self.step_seconds += secs;
        self.times.accumulate(&stats.times);
        self.eroded_mass += stats.eroded_mass;
        self.deposited_mass += stats.deposited_mass;
        self.since_frame.0 += 1;
        self.since_frame.1 += secs;
        let solves = &mut self.solves_since_frame;
        solves.0 += u64::from(stats.pressure_iterations);
        solves.1 += u64::from(stats.divergence_iterations);
        solves.2 = solves.2.max(stats.divergence_error);
        if self.world.time + 1e-9 >= self.frame_time(self.next_frame) {
            self.frame()?;
        }
        Ok(stats)
    }

    /// The whole run: [`start`](Self::start), then [`step`](Self::step) until the pipeline's
    /// end or until `stop` is raised, calling `on_step` after every step. At the end the
    /// outputs get `summary.json` and the video; on a stop, a checkpoint instead.
    pub fn run(
        &mut self,
        stop: &AtomicBool,
        mut on_step: impl FnMut(&mut Simulation, &StepStats) -> Result<()>,
    ) -> Result<RunEnd> {
        let wall = Instant::now();
        let first_step = self.world.step;
        self.start()?;
        let mut completed = true;
        while self.running() {
            if stop.load(Ordering::SeqCst) {
                completed = false;
                break;
            }
            let stats = self.step()?;
            on_step(self, &stats)?;
        }
        let mut end = RunEnd {
            completed,
            steps: self.world.step - first_step,
            wall_seconds: wall.elapsed().as_secs_f64(),
            video: None,
        };
        if self.outputs.is_none() {
            return Ok(end);
        }
        if !completed {
            self.save_checkpoint()?;
            return Ok(end);
        }
        self.write_summary(end.steps, end.wall_seconds)?;
        if let (Some(render), Some(dir)) = (&self.pipeline.render, self.out_dir()) {
            if render.video {
                let fps = self.pipeline.run.fps;
                end.video = Some(spherode_render::encode_video(
                    &dir.join("frames"),
                    fps,
                    dir,
                )?);
            }
        }
        Ok(end)
    }

    /// Brings `world` up to date with the solver's own copy of the particles (a no-op on the
    /// CPU), for callers that look at the world between frames.
    pub fn sync(&mut self) -> Result<()> {
        Ok(self.solver.sync(&mut self.world)?)
    }

    /// The solver's handle on particles it keeps on a device (see
    /// [`Solver::device_particles`](spherode_core::Solver::device_particles)); `None` on the
    /// CPU, where [`world`](Self::world) is always current.
    pub fn device_particles(&self) -> Option<std::sync::Arc<dyn std::any::Any + Send + Sync>> {
        self.solver.device_particles()
    }

    /// The metrics of the current state (after a [`sync`](Self::sync)), by the same formulas
    /// as the rows of `metrics.csv`, numbered as the next frame and without timing.
    pub fn measure(&self) -> Row {
        let p = &self.pipeline;
        let mut row = Row::measure(&self.world, p.sph.rest_density, p.sph.gravity);
        row.frame = self.next_frame;
        row.eroded_mass_fraction = if self.initial_solid_mass > 0.0 {
            self.eroded_mass / self.initial_solid_mass
        } else {
            0.0
        };
        row.deposited_mass = self.deposited_mass;
        row
    }

    /// Exports, renders and records metrics for the current state as the next frame.
    fn frame(&mut self) -> Result<()> {
        self.sync()?;
        let k = self.next_frame;
        let mut row = self.measure();
        let steps = self.since_frame.0;
        row.ms_per_step = if steps > 0 {
            1e3 * self.since_frame.1 / steps as f64
        } else {
            0.0
        };
        let (density, divergence, error) = self.solves_since_frame;
        let per_step = |k: u64| k as f32 / steps.max(1) as f32;
        row.pressure_iterations = per_step(density);
        row.divergence_iterations = per_step(divergence);
        row.divergence_error = error;
        self.rows.push(row);
        self.since_frame = (0, 0.0);
        self.solves_since_frame = (0, 0, 0.0);
        if let Some(out) = &mut self.outputs {
            let p = &self.pipeline;
            let frame = Frame {
                index: k,
                time: self.world.time,
                steps: self.world.step,
                particles: &self.world.particles,
                spacing: p.scene.spacing,
            };
            if k.is_multiple_of(p.export.every as usize) {
                for e in &mut out.exporters {
                    e.write(&frame, &out.dir)?;
                }
                if let Some(s) = &mut out.surface {
                    let dir = out.dir.join(spherode_surface::SURFACE_DIR);
                    for m in s.write_frame(frame.particles, frame.spacing, k, &dir)? {
                        self.surface_meshes += 1;
                        self.surface_seconds += m.seconds;
                    }
                }
            }
            if let (Some(r), Some(settings)) = (&mut out.renderer, &p.render) {
                let camera = spherode_render::camera_for(settings, &p.scene.domain);
                let splats =
                    spherode_render::splats_from_frame_facing(&frame, settings, camera.eye);
                let image = r.render(&splats, &camera, &settings.lighting)?;
                let path = out.dir.join("frames").join(format!("frame_{k:05}.png"));
                spherode_render::write_png(&path, &image)?;
            }
            write_bytes_atomic(
                &out.dir.join("metrics.csv"),
                metrics::csv(&self.rows).as_bytes(),
            )?;
        }
        self.next_frame += 1;
        let every = self.pipeline.run.checkpoint_every as usize;
        if self.outputs.is_some() && every > 0 && self.next_frame.is_multiple_of(every) {
            self.save_checkpoint()?;
        }
        Ok(())
    }

    /// Saves the whole state so `--resume` continues bit-exactly.
    pub fn save_checkpoint(&mut self) -> Result<()> {
        let dir = self
            .out_dir()
            .ok_or(Error::NoOutputs("a checkpoint"))?
            .to_path_buf();
        let c = self.checkpoint()?;
        checkpoint::save(&dir, &c)
    }

    /// The whole run state (after a [`sync`](Self::sync)), as [`save_checkpoint`] writes it,
    /// for callers that keep or write checkpoints themselves (the Python bindings).
    ///
    /// [`save_checkpoint`]: Self::save_checkpoint
    pub fn checkpoint(&mut self) -> Result<Checkpoint> {
        self.sync()?;
        Ok(Checkpoint {
            world: self.world.clone(),
            next_frame: self.next_frame,
            eroded_mass: self.eroded_mass,
            deposited_mass: self.deposited_mass,
            initial_solid_mass: self.initial_solid_mass,
            rows: self.rows.clone(),
            pipeline_hash: Some(checkpoint::pipeline_hash(&self.pipeline)),
        })
    }

    /// A simulation without outputs that continues from `checkpoint` exactly as
    /// `spherode run --resume` would (same state, frame numbering and metrics rows).
    pub fn resume_without_outputs(
        pipeline: Pipeline,
        reg: &Registry,
        checkpoint: Checkpoint,
    ) -> Result<Simulation> {
        Simulation::build(pipeline, reg, Some(checkpoint))
    }

    /// `summary.json`: counts, speed per phase and the last metrics row of a finished run.
    fn write_summary(&self, steps: u64, secs: f64) -> Result<()> {
        let Some(dir) = self.out_dir() else {
            return Err(Error::NoOutputs("a summary"));
        };
        let text = serde_json::to_string_pretty(&self.summary(steps, secs))
            .expect("a JSON value built in memory serializes");
        write_bytes_atomic(&dir.join("summary.json"), text.as_bytes())?;
        Ok(())
    }

    /// What `summary.json` holds, for `steps` steps taken in `secs` wall-clock seconds:
    /// counts per phase, speed per phase, frames, the last metrics row, and the surface
    /// meshes written (when `export.surface` is on). `spherode run --json` prints it.
    pub fn summary(&self, steps: u64, secs: f64) -> serde_json::Value {
        let p = &self.world.particles;
        let per = |ms: f64| if steps > 0 { ms / steps as f64 } else { 0.0 };
        let t = &self.times;
        serde_json::json!({
            "name": self.pipeline.name,
            "particles": p.len(),
            "fluid": p.count(Phase::Fluid),
            "solid": p.count(Phase::Solid),
            "sediment": p.count(Phase::Sediment),
            "boundary": p.count(Phase::Boundary),
            "steps": self.world.step,
            "simulated_time": self.world.time,
            "wall_seconds": secs,
            "steps_per_second": steps as f64 / secs.max(1e-9),
            "ms_per_step": {
                "neighbors": per(t.neighbors),
                "density": per(t.density),
                "forces": per(t.forces),
                "pressure": per(t.pressure),
                "integrate": per(t.integrate),
                "erosion": per(t.erosion),
                "total": per(t.total()),
            },
            "frames": self.rows.len(),
            "renderer": self.renderer_name,
            "final": self.rows.last(),
            "surface": self.outputs.as_ref().and_then(|o| o.surface.as_ref()).map(|_| {
                serde_json::json!({
                    "meshes": self.surface_meshes,
                    "seconds": self.surface_seconds,
                    "seconds_per_mesh": self.surface_seconds / (self.surface_meshes.max(1) as f64),
                })
            }),
        })
    }
}

/// The exporters the pipeline's `export` section switches on.
fn exporters(p: &Pipeline, reg: &Registry) -> Result<Vec<Box<dyn Exporter>>> {
    let ex = &p.export;
    let mut out: Vec<Box<dyn Exporter>> = Vec::new();
    if ex.ply {
        let params = params([("ascii", ex.ascii), ("skip_boundary", ex.skip_boundary)]);
        out.push(reg.create::<ExporterKind>("ply", &params)?);
    }
    if ex.vtk {
        let params = params([("skip_boundary", ex.skip_boundary)]);
        out.push(reg.create::<ExporterKind>("vtk", &params)?);
    }
    for e in &ex.exporters {
        out.push(reg.create::<ExporterKind>(&e.kind, &e.params)?);
    }
    Ok(out)
}

/// Stage params as the registry takes them (what `(key: value, ...)` in RON parses to).
fn params<const N: usize>(pairs: [(&str, bool); N]) -> ron::Value {
    ron::Value::Map(pairs.into_iter().collect())
}
