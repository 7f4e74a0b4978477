//! Standard output for every subcommand: one place that writes it and reports failures as
//! errors instead of panicking, as `println!` does.
//!
//! A reader that stops early (`spherode stages | head -1`) closes the pipe; the write then
//! fails with `BrokenPipe` (Rust ignores `SIGPIPE`), which `main` turns into a quiet exit 0, as
//! ripgrep does. Any other failure (`spherode stages > /dev/full`) is an ordinary error that
//! names stdout.

use std::fmt;
use std::io::{self, Write};

/// Writing to stdout failed; `main` tells a closed pipe from other failures by its kind.
#[derive(Debug)]
pub struct StdoutError(pub io::Error);

impl fmt::Display for StdoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "writing to stdout: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

impl StdoutError {
    /// True when the reader went away (the pipe was closed), which is no error of ours.
    pub fn is_broken_pipe(&self) -> bool {
        self.0.kind() == io::ErrorKind::BrokenPipe
    }
}

/// Writes `args` and a newline to stdout and flushes, so a failure shows here and not when
/// the process exits (where Rust drops it silently).
pub fn line(args: fmt::Arguments<'_>) -> Result<(), StdoutError> {
    let mut out = io::stdout().lock();
    out.write_fmt(args)
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush())
        .map_err(StdoutError)
}

/// `outln!("...", args)`: [`line`] with `format!` arguments, returning its `Result`.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::out::line(format_args!($($arg)*))
    };
}
pub(crate) use outln;
