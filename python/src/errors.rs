//! Library errors as Python exceptions: `PipelineError` with the location, `BlowUp` with the
//! step, time and particle, and the standard exceptions where one fits (`OSError`,
//! `ValueError`, `KeyboardInterrupt`).

use pyo3::exceptions::{
    PyException, PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;
use spherode_core::error::chain_message as chain;
use spherode_core::Error as CoreError;
use spherode_run::Error as RunError;

pyo3::create_exception!(
    spherode,
    SpherodeError,
    PyException,
    "Base class of spherode's own errors."
);
pyo3::create_exception!(
    spherode,
    PipelineError,
    SpherodeError,
    "A pipeline (or a `set` override, a stage name, a file it names) is wrong. Attributes: \
     `file`, `line`, `column` (1-based), `key` (the key path, e.g. `scene.spacing`); each \
     None where the error has no such part."
);
pyo3::create_exception!(
    spherode,
    BlowUp,
    SpherodeError,
    "The simulation blew up. Attributes: `step`, `time` (s), `particle` (index), `reason`."
);

/// An exception instance of type `T` with `message` and attributes `attrs`.
fn with_attrs<T: pyo3::PyTypeInfo>(message: String, attrs: &[(&str, Option<PyObject>)]) -> PyErr {
    let err = PyErr::new::<T, _>(message);
    Python::with_gil(|py| {
        let value = err.value(py);
        for (k, v) in attrs {
            // Setting an attribute on a fresh exception instance does not fail.
            let _ = value.setattr(*k, v.as_ref().map(|v| v.bind(py).clone()));
        }
    });
    err
}

/// The first `` `...` `` span of a message: the key path the core's messages name.
fn backquoted(message: &str) -> Option<String> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(message[start..start + len].to_string())
}

/// The key of a `--set key=value: ...` message.
fn set_key(message: &str) -> Option<String> {
    let rest = message.strip_prefix("--set ")?;
    Some(rest.split(['=', ':']).next()?.trim().to_string())
}

fn obj<T>(v: Option<T>) -> Option<PyObject>
where
    T: for<'py> IntoPyObject<'py>,
{
    Python::with_gil(|py| v.and_then(|v| pyo3::IntoPyObjectExt::into_py_any(v, py).ok()))
}

/// A `PipelineError` naming what it can.
pub(crate) fn pipeline_error(
    message: String,
    file: Option<String>,
    line: Option<usize>,
    column: Option<usize>,
    key: Option<String>,
) -> PyErr {
    with_attrs::<PipelineError>(
        message,
        &[
            ("file", obj(file)),
            ("line", obj(line)),
            ("column", obj(column)),
            ("key", obj(key)),
        ],
    )
}

/// A core error as the Python exception that fits it.
pub(crate) fn core(e: CoreError) -> PyErr {
    let message = e.to_string();
    match e {
        CoreError::Parse { location, .. } => {
            let is_pipeline = location
                .file
                .extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("ron"));
            let file = Some(location.file.display().to_string());
            if is_pipeline {
                let key = message
                    .split_once(": at `")
                    .and_then(|(_, r)| r.split_once('`'))
                    .map(|(k, _)| k.to_string());
                pipeline_error(message, file, location.line, location.column, key)
            } else {
                // A mesh or cloud: a ValueError that still says where.
                with_attrs::<PyValueError>(
                    message,
                    &[
                        ("file", obj(file)),
                        ("line", obj(location.line)),
                        ("column", obj(location.column)),
                    ],
                )
            }
        }
        CoreError::PipelineFile { key, path, .. } => pipeline_error(
            message,
            Some(path.display().to_string()),
            None,
            None,
            Some(key),
        ),
        CoreError::Invalid(m) => {
            let key = set_key(&m).or_else(|| backquoted(&m));
            pipeline_error(message, None, None, None, key)
        }
        CoreError::UnknownStage { kind, .. } | CoreError::StageParams { kind, .. } => {
            pipeline_error(message, None, None, None, Some(kind))
        }
        CoreError::BlowUp {
            step,
            time,
            particle,
            reason,
        } => with_attrs::<BlowUp>(
            message,
            &[
                ("step", obj(Some(step))),
                ("time", obj(Some(time))),
                ("particle", obj(Some(particle))),
                ("reason", obj(Some(reason))),
            ],
        ),
        CoreError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(message)
        }
        CoreError::Io { .. } => PyOSError::new_err(message),
        CoreError::Input(_) => PyValueError::new_err(message),
        CoreError::Gpu(_) => PyRuntimeError::new_err(message),
        CoreError::Interrupted => PyKeyboardInterrupt::new_err(message),
        _ => SpherodeError::new_err(message),
    }
}

/// A run error as the Python exception that fits it.
pub(crate) fn run(e: RunError) -> PyErr {
    match e {
        RunError::Core(e) => core(e),
        RunError::Solid {
            index,
            mesh,
            source,
        } => {
            let message = format!("scene.solids[{index}] ({}): {source}", mesh.display());
            pipeline_error(
                message,
                Some(mesh.display().to_string()),
                None,
                None,
                Some(format!("scene.solids[{index}].mesh")),
            )
        }
        RunError::NoCheckpoint { .. } => PyFileNotFoundError::new_err(chain(&e)),
        other => SpherodeError::new_err(chain(&other)),
    }
}
