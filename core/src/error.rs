//! The one error type of the library crates.
//!
//! Every variant that comes from a file carries a [`Location`], so a user sees
//! `pipelines/x.ron:12:7: ...` and can jump straight to the mistake.

use std::borrow::Cow;
use std::fmt;
use std::path::PathBuf;

/// The most characters of input text (a token, a word, a `--set`) an error message quotes.
pub const QUOTE_CHARS: usize = 80;

/// The most characters a parse error's message keeps, whatever a parser put in it.
pub const MESSAGE_CHARS: usize = 1000;

/// An error and its causes on one line, each said once: a cause whose text the previous
/// piece already contains is dropped (an OS error wrapped with its own text), and one that
/// extends the previous piece replaces it. Every place that shows a chain to a user (the
/// CLI, the Python exceptions, nested library errors) uses this, so none prints a cause twice.
pub fn chain_message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut pieces: Vec<String> = Vec::new();
    let mut cur: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(c) = cur {
        let text = c.to_string();
        match pieces.last_mut() {
            Some(last) if last.contains(&text) => {}
            Some(last) if text.starts_with(last.as_str()) => *last = text,
            _ => pieces.push(text),
        }
        cur = c.source();
    }
    pieces.join(": ")
}

/// `text` as an error message quotes it: whole up to [`QUOTE_CHARS`] characters, else its
/// first [`QUOTE_CHARS`] characters, `…` and its length, so a 5 MB token gives a short line.
pub fn quote(text: &str) -> Cow<'_, str> {
    cap(text, QUOTE_CHARS)
}

/// `text` with every whitespace-free run longer than [`QUOTE_CHARS`] characters cut as
/// [`quote`] cuts it, for messages that a parser (ron, serde) built around the user's input
/// (`Unexpected field named `…``); the rest is kept as it is.
pub fn cap_tokens(text: &str) -> Cow<'_, str> {
    if text
        .split_whitespace()
        .all(|t| t.chars().nth(QUOTE_CHARS).is_none())
    {
        return Cow::Borrowed(text);
    }
    let mut out = String::new();
    let mut rest = text;
    while !rest.is_empty() {
        let ws = rest.len() - rest.trim_start().len();
        out.push_str(&rest[..ws]);
        rest = &rest[ws..];
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        out.push_str(&quote(&rest[..end]));
        rest = &rest[end..];
    }
    Cow::Owned(out)
}

/// `text` cut to its first `max` characters plus `… (N bytes in all)` when longer.
pub fn cap(text: &str, max: usize) -> Cow<'_, str> {
    match text.char_indices().nth(max) {
        None => Cow::Borrowed(text),
        Some((i, _)) => Cow::Owned(format!("{}… ({} bytes in all)", &text[..i], text.len())),
    }
}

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
    #[error("unknown {kind} '{}'; known: {known}", quote(name))]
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

    /// A parse error at `location`; a message longer than [`MESSAGE_CHARS`] (a parser that
    /// quoted a huge token) is cut.
    pub fn parse(location: Location, message: impl Into<String>) -> Self {
        let message = message.into();
        let message = match cap(&cap_tokens(&message), MESSAGE_CHARS) {
            Cow::Borrowed(_) if message.len() <= MESSAGE_CHARS => message,
            cut => cut.into_owned(),
        };
        Error::Parse { location, message }
    }
}

/// Result with spherode's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod quote_tests {
    use super::*;

    #[test]
    fn long_input_is_quoted_short_with_its_length() {
        assert_eq!(quote("abc"), "abc");
        let long = "é".repeat(100);
        let q = quote(&long);
        assert!(
            q.starts_with(&"é".repeat(80)) && q.ends_with("… (200 bytes in all)"),
            "{q}"
        );
        let m = format!("Unexpected field named `{}` here", "x".repeat(5_000_000));
        let c = cap_tokens(&m);
        assert!(
            c.len() < 200 && c.starts_with("Unexpected field named `x") && c.ends_with(" here"),
            "{c}"
        );
        assert_eq!(cap_tokens("short words stay"), "short words stay");
        let e = Error::parse(Location::file("f"), m);
        assert!(e.to_string().len() < 200, "{e}");
    }
}
