//! `spherode.Simulation`: a [`spherode_run::Simulation`] without outputs, stepped from
//! Python with the GIL released, measured by the same formulas as `metrics.csv`.

use crate::errors;
use crate::pipeline::PyPipeline;
use crate::sample::vec3_array;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spherode_core::atomic_file::write_bytes_atomic;
use spherode_core::{Frame, Phase, Pipeline};
use spherode_run::{checkpoint, metrics, Row, Simulation};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};
use std::time::Instant;

/// The name of the resolved pipeline inside a checkpoint folder, as `spherode run` writes it.
const PIPELINE_FILE: &str = "pipeline.ron";

/// A run in memory (nothing written unless asked): `step`, `run`, `particles`, `metrics`,
/// `checkpoint` / `resume`, `render`.
///
/// Steps release the GIL; Ctrl-C raises KeyboardInterrupt after the step in progress, and the
/// simulation stays usable (call `step` or `run` again to go on).
#[pyclass(name = "Simulation", module = "spherode")]
pub struct PySimulation {
    sim: Mutex<Simulation>,
    /// Steps taken through this object (a resumed run's earlier steps excluded).
    stepped: AtomicU64,
}

impl PySimulation {
    fn lock(&self) -> MutexGuard<'_, Simulation> {
        self.sim.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn from_pipeline(pipeline: &PyPipeline, py: Python<'_>) -> PyResult<PySimulation> {
        pipeline.load_plugins()?;
        let p = pipeline.inner.clone();
        let sim = py
            .allow_threads(|| Simulation::without_outputs(p, &crate::registry()))
            .map_err(errors::run)?;
        Ok(PySimulation {
            sim: Mutex::new(sim),
            stepped: AtomicU64::new(0),
        })
    }
}

/// A metrics row as a dict, in the column order of `metrics.csv`.
fn row_dict<'py>(py: Python<'py>, row: &Row) -> PyResult<Bound<'py, PyDict>> {
    let value = serde_json::to_value(row).expect("a row serializes");
    let d = PyDict::new(py);
    for key in metrics::HEADER.split(',') {
        match value.get(key) {
            Some(serde_json::Value::Number(n)) => {
                if let Some(i) = n.as_u64() {
                    d.set_item(key, i)?;
                } else if let Some(i) = n.as_i64() {
                    d.set_item(key, i)?;
                } else {
                    d.set_item(key, n.as_f64())?;
                }
            }
            Some(serde_json::Value::Null) | None => d.set_item(key, py.None())?,
            Some(other) => d.set_item(key, other.to_string())?,
        }
    }
    Ok(d)
}

/// Steps `sim` once with the GIL released (frame 0 first, if not recorded yet).
fn one_step(py: Python<'_>, sim: &mut Simulation) -> PyResult<()> {
    py.allow_threads(|| {
        if sim.rows.is_empty() {
            sim.start()?;
        }
        sim.step().map(|_| ())
    })
    .map_err(errors::run)
}

#[pymethods]
impl PySimulation {
    /// Sets up the run of `pipeline` (a `Pipeline`) from t = 0: world, solver, frame
    /// schedule, exactly as `spherode run` does.
    /// `pipeline` may also be a path to a pipeline file.
    #[new]
    fn new(py: Python<'_>, pipeline: &Bound<'_, PyAny>) -> PyResult<PySimulation> {
        if let Ok(p) = pipeline.downcast::<PyPipeline>() {
            return PySimulation::from_pipeline(p.get(), py);
        }
        let path: PathBuf = pipeline.extract()?;
        let p = PyPipeline {
            inner: spherode_core::pipeline::load_pipeline(&path).map_err(errors::core)?,
            source: Some(path),
        };
        PySimulation::from_pipeline(&p, py)
    }

    /// Takes `n` solver steps (ignoring the pipeline's duration). Records a metrics row
    /// whenever a frame is due, as `spherode run` does. Returns the simulated time.
    #[pyo3(signature = (n=1))]
    fn step(&self, py: Python<'_>, n: u64) -> PyResult<f64> {
        let mut sim = self.lock();
        for _ in 0..n {
            one_step(py, &mut sim)?;
            self.stepped.fetch_add(1, Ordering::Relaxed);
            py.check_signals()?;
        }
        Ok(sim.world.time)
    }

    /// Steps until the pipeline's duration (or `run.max_steps`), or until simulated time
    /// `until` (s) if given first; calls `every_frame(self)` after every frame recorded
    /// (frame 0 included), as `spherode run` writes one. Returns the number of steps taken.
    #[pyo3(signature = (until=None, every_frame=None))]
    fn run(
        slf: &Bound<'_, Self>,
        until: Option<f64>,
        every_frame: Option<PyObject>,
    ) -> PyResult<u64> {
        let py = slf.py();
        let me = slf.borrow();
        let mut steps = 0;
        loop {
            let frames_before;
            {
                let mut sim = me.lock();
                if sim.rows.is_empty() {
                    let s: &mut Simulation = &mut sim;
                    py.allow_threads(|| s.start()).map_err(errors::run)?;
                    drop(sim);
                    if let Some(cb) = &every_frame {
                        cb.call1(py, (slf,))?;
                    }
                    continue;
                }
                let past_until = until.is_some_and(|u| sim.world.time + 1e-12 >= u);
                if !sim.running() || past_until {
                    return Ok(steps);
                }
                frames_before = sim.rows.len();
                one_step(py, &mut sim)?;
                me.stepped.fetch_add(1, Ordering::Relaxed);
                steps += 1;
                if sim.rows.len() == frames_before {
                    drop(sim);
                    py.check_signals()?;
                    continue;
                }
            }
            if let Some(cb) = &every_frame {
                cb.call1(py, (slf,))?;
            }
            py.check_signals()?;
        }
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.lock().world.time
    }

    /// Solver steps taken since t = 0.
    #[getter]
    fn steps(&self) -> u64 {
        self.lock().world.step
    }

    /// The time step the next step will use (s).
    #[getter]
    fn dt(&self) -> f32 {
        self.lock().world.dt
    }

    /// True while the pipeline's duration (and step budget) is not reached.
    #[getter]
    fn running(&self) -> bool {
        self.lock().running()
    }

    /// The resolved pipeline this run uses.
    #[getter]
    fn pipeline(&self) -> PyPipeline {
        PyPipeline {
            inner: self.lock().pipeline.clone(),
            source: None,
        }
    }

    /// Every particle (walls included) as a dict of new numpy arrays: `position` and
    /// `velocity` (N, 3) float32, `density` and `pressure` (N,) float32, `mass` (N,) float32,
    /// `phase` (N,) uint8 (0 fluid, 1 solid, 2 sediment, 3 boundary), `id` (N,) uint32,
    /// `eroded_depth` (N,) float32 (a solid particle's depth below its solid's surface as
    /// sampled: where it is exposed, how deep the bed has worn). Order follows the solver's
    /// spatial sort; `id` is stable across steps.
    #[getter]
    fn particles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut sim = self.lock();
        sim.sync().map_err(errors::run)?;
        let p = &sim.world.particles;
        let three =
            |v: &[glam::Vec3A]| -> Vec<[f32; 3]> { v.iter().map(|x| x.to_array()).collect() };
        let d = PyDict::new(py);
        d.set_item("position", vec3_array(py, &three(&p.position)))?;
        d.set_item("velocity", vec3_array(py, &three(&p.velocity)))?;
        d.set_item("density", p.density.clone().into_pyarray(py))?;
        d.set_item("pressure", p.pressure.clone().into_pyarray(py))?;
        d.set_item("mass", p.mass.clone().into_pyarray(py))?;
        let phase: Vec<u8> = p.phase.iter().map(|&ph| ph as u8).collect();
        d.set_item("phase", phase.into_pyarray(py))?;
        d.set_item("id", p.id.clone().into_pyarray(py))?;
        let depth = if p.depth.len() == p.len() {
            p.depth.clone()
        } else {
            vec![0.0; p.len()]
        };
        d.set_item("eroded_depth", depth.into_pyarray(py))?;
        Ok(d)
    }

    /// The metrics of the current state as a dict with the columns of `metrics.csv` (timing
    /// columns are those of the last frame recorded).
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut sim = self.lock();
        sim.sync().map_err(errors::run)?;
        let mut row = sim.measure();
        if let Some(last) = sim.rows.last() {
            row.ms_per_step = last.ms_per_step;
        }
        row_dict(py, &row)
    }

    /// Every metrics row recorded so far (one per frame), as `metrics.csv` holds them.
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let sim = self.lock();
        sim.rows.iter().map(|r| row_dict(py, r)).collect()
    }

    /// Milliseconds per step taken through this object: `total` (wall clock of the solver
    /// steps, as `metrics.csv`'s `ms_per_step`), and per phase where the solver times them
    /// (`neighbors`, `density`, `forces`, `pressure` (an implicit solve), `integrate`,
    /// `erosion`); `steps` counts them.
    #[getter]
    fn ms_per_step<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = self.lock();
        let steps = self.stepped.load(Ordering::Relaxed);
        let n = steps.max(1) as f64;
        let t = &sim.times;
        let d = PyDict::new(py);
        d.set_item("neighbors", t.neighbors / n)?;
        d.set_item("density", t.density / n)?;
        d.set_item("forces", t.forces / n)?;
        d.set_item("pressure", t.pressure / n)?;
        d.set_item("integrate", t.integrate / n)?;
        d.set_item("erosion", t.erosion / n)?;
        d.set_item("total", 1e3 * sim.step_seconds / n)?;
        d.set_item("steps", steps)?;
        Ok(d)
    }

    /// Writes the whole state into the folder `path` (created if needed) as `spherode run`
    /// leaves it: `checkpoint.json` and the resolved `pipeline.ron`. `Simulation.resume`
    /// (or `spherode run --resume path`) continues from it bit-exactly.
    fn checkpoint(&self, py: Python<'_>, path: PathBuf) -> PyResult<PathBuf> {
        let mut guard = self.lock();
        let sim: &mut Simulation = &mut guard;
        py.allow_threads(|| -> spherode_run::Result<()> {
            let c = sim.checkpoint()?;
            std::fs::create_dir_all(&path).map_err(|e| spherode_core::Error::io(&path, e))?;
            write_bytes_atomic(&path.join(PIPELINE_FILE), sim.pipeline.to_ron().as_bytes())?;
            checkpoint::save(&path, &c)
        })
        .map_err(errors::run)?;
        Ok(path)
    }

    /// Continues the run saved in the folder `path` (by `checkpoint`, or by `spherode run`
    /// on Ctrl-C or `run.checkpoint_every`), with its `pipeline.ron` unless `pipeline` is given.
    /// Either must be the pipeline the checkpoint was written with (its hash is recorded; only
    /// `run.duration` and `run.max_steps` may differ): another raises `SpherodeError`.
    #[staticmethod]
    #[pyo3(signature = (path, pipeline=None))]
    fn resume(
        py: Python<'_>,
        path: PathBuf,
        pipeline: Option<PyRef<'_, PyPipeline>>,
    ) -> PyResult<PySimulation> {
        let p: PyPipeline = match pipeline {
            Some(p) => p.clone(),
            None => PyPipeline {
                inner: spherode_core::pipeline::load_pipeline(&path.join(PIPELINE_FILE))
                    .map_err(errors::core)?,
                source: Some(path.join(PIPELINE_FILE)),
            },
        };
        p.load_plugins()?;
        let c = checkpoint::load(&path).map_err(errors::run)?;
        checkpoint::check_pipeline(&c, &p.inner, &path).map_err(errors::run)?;
        let inner: Pipeline = p.inner.clone();
        let sim = py
            .allow_threads(|| Simulation::resume_without_outputs(inner, &crate::registry(), c))
            .map_err(errors::run)?;
        Ok(PySimulation {
            sim: Mutex::new(sim),
            stepped: AtomicU64::new(0),
        })
    }

    /// Renders the current state as `spherode run` renders a frame (the pipeline's `render`
    /// settings, or their defaults), returning an (H, W, 4) uint8 array. `width`, `height`
    /// and `renderer` override the pipeline's.
    #[pyo3(signature = (width=None, height=None, renderer=None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        width: Option<u32>,
        height: Option<u32>,
        renderer: Option<String>,
    ) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        let mut sim = self.lock();
        sim.sync().map_err(errors::run)?;
        let p = &sim.pipeline;
        let mut settings = p.render.clone().unwrap_or_default();
        if let Some(w) = width {
            settings.width = w;
        }
        if let Some(h) = height {
            settings.height = h;
        }
        if let Some(r) = renderer {
            settings.renderer = spherode_core::pipeline::StageSpec::named(&r);
        }
        let frame = Frame {
            index: sim.rows.len(),
            time: sim.world.time,
            steps: sim.world.step,
            particles: &sim.world.particles,
            spacing: p.scene.spacing,
        };
        let camera = spherode_render::camera_for(&settings, &p.scene.domain);
        let splats = spherode_render::splats_from_frame_facing(&frame, &settings, camera.eye);
        let name = settings.renderer.kind.clone();
        crate::render::render_splats(py, &name, &splats, &camera, &settings)
    }

    /// Particle counts per phase.
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = self.lock();
        let p = &sim.world.particles;
        let d = PyDict::new(py);
        d.set_item("fluid", p.count(Phase::Fluid))?;
        d.set_item("solid", p.count(Phase::Solid))?;
        d.set_item("sediment", p.count(Phase::Sediment))?;
        d.set_item("boundary", p.count(Phase::Boundary))?;
        d.set_item("total", p.len())?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let sim = self.lock();
        format!(
            "Simulation({:?}, t={:.6} s, step {}, {} particles)",
            sim.pipeline.name,
            sim.world.time,
            sim.world.step,
            sim.world.particles.len()
        )
    }
}

/// What [`rust_loop`] returns.
type LoopResult<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, numpy::PyArray1<u32>>,
    f64,
    f64,
);

/// The Rust loop, for tests and timing: `pipeline` set up and run for `steps` steps by
/// [`Simulation::run`] with no Python in between. Returns (positions (N, 3), ids (N,),
/// seconds in solver steps, wall seconds of the loop).
#[pyfunction]
pub fn rust_loop<'py>(
    py: Python<'py>,
    pipeline: PyRef<'_, PyPipeline>,
    steps: u64,
) -> PyResult<LoopResult<'py>> {
    pipeline.load_plugins()?;
    let mut p = pipeline.inner.clone();
    p.run.max_steps = Some(steps);
    p.run.duration = f64::MAX;
    let (positions, ids, step_seconds, wall) = py
        .allow_threads(|| -> spherode_run::Result<_> {
            let mut sim = Simulation::without_outputs(p, &crate::registry())?;
            let stop = AtomicBool::new(false);
            let t0 = Instant::now();
            sim.run(&stop, |_, _| Ok(()))?;
            let wall = t0.elapsed().as_secs_f64();
            sim.sync()?;
            let pos: Vec<[f32; 3]> = sim
                .world
                .particles
                .position
                .iter()
                .map(|x| x.to_array())
                .collect();
            Ok((pos, sim.world.particles.id.clone(), sim.step_seconds, wall))
        })
        .map_err(errors::run)?;
    Ok((
        vec3_array(py, &positions),
        ids.into_pyarray(py),
        step_seconds,
        wall,
    ))
}
