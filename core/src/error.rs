//! The one error type of the library crates.
//!
//! Every variant that comes from a file carries a [`Location`], so a user sees
//! `pipelines/x.ron:12:7: ...` and can jump straight to the mistake.

use std::fmt;
use std::path::PathBuf;

/// Where in which file something went wrong; line and column are 1-based and optional
/// because not every format (or every error) has them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file the problem is in.
    pub file: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
}

impl Location {
    /// A location that names only the file.
    pub fn file(file: impl Into<PathBuf>) -> Self {
        Location {
            file: file.into(),
            line: None,
            column: None,
        }
    }

    /// A location with a line (and optionally a column).
    pub fn at(file: impl Into<PathBuf>, line: usize, column: Option<usize>) -> Self {
        Location {
            file: file.into(),
            line: Some(line),
            column,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        Ok(())
    }
}

/// Everything that can go wrong in spherode's library crates.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading or writing a file failed at the OS level.
    #[error("{path}: {source}")]
    Io {
        /// The file involved.
        path: PathBuf,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// A file's content is malformed (bad RON, bad OBJ, bad PLY, ...).
    #[error("{location}: {message}")]
    Parse {
        /// Where the problem is.
        location: Location,
        /// What is wrong, in the user's terms.
        message: String,
    },
    /// A stage name that the registry does not know; lists the names that exist.
    #[error("unknown {kind} '{name}'; known: {known}")]
    UnknownStage {
        /// The stage kind, e.g. `neighbor_search`.
        kind: String,
        /// The name that was asked for.
        name: String,
        /// The registered names, comma separated.
        known: String,
    },
    /// A stage's parameters do not fit its schema.
    #[error("{kind} '{name}': bad params: {message}")]
    StageParams {
        /// The stage kind.
        kind: String,
        /// The stage name.
        name: String,
        /// What serde or the stage said.
        message: String,
    },
    /// A file the pipeline names cannot be read; names the key, so the user knows which
    /// setting to fix, as well as the file.
    #[error("`{key}`: cannot read {}: {source}", path.display())]
    PipelineFile {
        /// The key path, e.g. `scene.solids[0].mesh`.
        key: String,
        /// The file, as resolved against the pipeline's folder.
        path: PathBuf,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// The pipeline is well formed but physically or logically wrong.
    #[error("invalid pipeline: {0}")]
    Invalid(String),
    /// Input data (a mesh, a cloud, an image size) cannot be processed.
    #[error("{0}")]
    Input(String),
    /// The simulation blew up; names the step, time and particle.
    #[error("simulation blew up at step {step} (t = {time:.6} s), particle {particle}: {reason}")]
    BlowUp {
        /// The step number that produced the bad state.
        step: u64,
        /// Simulated time at that step.
        time: f64,
        /// Index of the first offending particle.
        particle: usize,
        /// What was wrong (NaN position, speed over the limit, ...).
        reason: String,
    },
    /// A GPU device could not be had or failed.
    #[error("gpu: {0}")]
    Gpu(String),
    /// A plugin could not be loaded or failed a call.
    #[error("plugin {path}: {message}")]
    Plugin {
        /// The library file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The run was interrupted by the user (Ctrl-C); a checkpoint may have been written.
    #[error("interrupted")]
    Interrupted,
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// A parse error at `location`.
    pub fn parse(location: Location, message: impl Into<String>) -> Self {
        Error::Parse {
            location,
            message: message.into(),
        }
    }
}

/// Result with spherode's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
