//! The run crate's error: the library crates' own errors plus what only a run can get wrong.

use std::path::PathBuf;

/// Everything that can stop a run.
///
/// The causes stay reachable through [`std::error::Error::source`] rather than pasted into
/// the message, so the app's `{:#}` prints each link of the chain once.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A stage, the solver or an output failed; its message already names the file or step.
    #[error(transparent)]
    Core(#[from] spherode_core::Error),
    /// A pipeline solid could not be sampled; names which one, since a scene may have several.
    #[error("scene.solids[{index}] ({})", mesh.display())]
    Solid {
        /// Index in `scene.solids`.
        index: usize,
        /// The solid's mesh file.
        mesh: PathBuf,
        /// Why it failed.
        #[source]
        source: spherode_core::Error,
    },
    /// `--resume` named a folder without a readable checkpoint.
    #[error("{}: no checkpoint", path.display())]
    NoCheckpoint {
        /// The checkpoint file looked for.
        path: PathBuf,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// The checkpoint exists but does not parse (truncated by hand, another version).
    #[error("{}: corrupt checkpoint", path.display())]
    CorruptCheckpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What serde_json said.
        #[source]
        source: serde_json::Error,
    },
    /// The checkpoint parses but cannot be trusted: its content hash or step does not match,
    /// or its arrays disagree in length or hold non-finite or far-away values.
    #[error("{}: damaged checkpoint: {reason}", path.display())]
    DamagedCheckpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The checkpoint belongs to another pipeline than the one it would continue with.
    #[error("{}: {reason}; refused, since resuming would mix two runs", path.display())]
    CheckpointPipeline {
        /// The checkpoint file.
        path: PathBuf,
        /// What does not match.
        reason: String,
    },
    /// Something asked to write files of a simulation built without an output folder.
    #[error("this simulation writes no outputs, so it cannot save {0}")]
    NoOutputs(&'static str),
}

/// Result with the run crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
