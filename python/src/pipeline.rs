//! `spherode.Pipeline`: a pipeline file loaded, overridden and checked as the CLI does.

use crate::errors;
use pyo3::prelude::*;
use spherode_core::pipeline::{
    apply_overrides, check_files, load_pipeline, parse_pipeline, validate_physics, validate_stages,
};
use spherode_core::{plugin_host, Pipeline};
use std::path::PathBuf;

/// A loaded pipeline (RON), with `set` overrides applied.
///
/// `Pipeline.load(path, set={"scene.spacing": 0.01})` is `spherode validate path --set
/// scene.spacing=0.01` without the checks; `validate()` runs them. Paths in it are absolute,
/// so `to_ron()` loads again from anywhere (that is how it pickles).
#[pyclass(name = "Pipeline", module = "spherode", frozen)]
#[derive(Clone)]
pub struct PyPipeline {
    /// The pipeline with every default filled in.
    pub(crate) inner: Pipeline,
    /// The file it was loaded from, for messages; `None` from text.
    pub(crate) source: Option<PathBuf>,
}

impl PyPipeline {
    /// Loads the plugins the pipeline names that are not loaded yet.
    pub(crate) fn load_plugins(&self) -> PyResult<()> {
        for path in &self.inner.plugins {
            let loaded = crate::plugin_loaded(&crate::registry(), path);
            if !loaded {
                let mut reg = crate::registry_mut();
                plugin_host::load_plugin(path, &mut reg).map_err(errors::core)?;
            }
        }
        Ok(())
    }

    fn with_file(&self, e: spherode_core::Error) -> PyErr {
        let err = errors::core(e);
        Python::with_gil(|py| {
            let v = err.value(py);
            if let Some(src) = &self.source {
                if v.getattr("file").map(|f| f.is_none()).unwrap_or(false) {
                    let _ = v.setattr("file", src.display().to_string());
                }
            }
        });
        err
    }
}

#[pymethods]
impl PyPipeline {
    /// Reads a pipeline file and applies `set` overrides: a dict `{"scene.spacing": 0.01}`
    /// (values as Python numbers, bools, strings, tuples) or a list of `"key=value"` strings,
    /// exactly what `--set` takes. Raises `PipelineError` with `file`, `line`, `column` and
    /// `key` where the error has them.
    #[staticmethod]
    #[pyo3(signature = (path, set=None))]
    fn load(path: PathBuf, set: Option<&Bound<'_, PyAny>>) -> PyResult<PyPipeline> {
        let base = load_pipeline(&path).map_err(errors::core)?;
        let p = PyPipeline {
            inner: base,
            source: Some(path),
        };
        match set {
            Some(set) => p.with_set(set),
            None => Ok(p),
        }
    }

    /// Parses pipeline RON text (paths as written: relative ones are taken from the current
    /// folder); `file` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, file=None))]
    fn from_ron(text: &str, file: Option<PathBuf>) -> PyResult<PyPipeline> {
        let name = file
            .clone()
            .unwrap_or_else(|| PathBuf::from("<pipeline>.ron"));
        let inner = parse_pipeline(text, &name).map_err(errors::core)?;
        Ok(PyPipeline {
            inner,
            source: file,
        })
    }

    /// A copy with `set` overrides applied (a dict or `"key=value"` strings, as in `load`).
    fn with_set(&self, set: &Bound<'_, PyAny>) -> PyResult<PyPipeline> {
        let sets: Vec<String> = set
            .py()
            .import("spherode._convert")?
            .getattr("set_strings")?
            .call1((set,))?
            .extract()?;
        let inner = apply_overrides(&self.inner, &sets).map_err(|e| self.with_file(e))?;
        Ok(PyPipeline {
            inner,
            source: self.source.clone(),
        })
    }

    /// The pipeline as RON with every default filled in (what `spherode validate` prints).
    fn to_ron(&self) -> String {
        self.inner.to_ron()
    }

    /// Checks what `spherode validate` checks: the plugins it names load, every stage name
    /// and its params resolve, the physics is consistent, every file it names can be read.
    /// Raises `PipelineError` naming the key; returns None when all is well.
    fn validate(&self) -> PyResult<()> {
        self.load_plugins()?;
        let reg = crate::registry();
        validate_stages(&self.inner, &reg).map_err(|e| self.with_file(e))?;
        validate_physics(&self.inner).map_err(|e| self.with_file(e))?;
        check_files(&self.inner).map_err(|e| self.with_file(e))?;
        Ok(())
    }

    /// The pipeline's `name`.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The file it was loaded from, or None.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.source.clone()
    }

    fn __repr__(&self) -> String {
        match &self.source {
            Some(p) => format!("Pipeline({:?}, from {})", self.inner.name, p.display()),
            None => format!("Pipeline({:?})", self.inner.name),
        }
    }

    /// Pickles as its RON text (paths are absolute), so it travels to dask workers.
    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<(PyObject, (String, Option<PathBuf>))> {
        let ctor = slf.get_type().getattr("from_ron")?.unbind();
        let me = slf.get();
        Ok((ctor, (me.inner.to_ron(), me.source.clone())))
    }
}
