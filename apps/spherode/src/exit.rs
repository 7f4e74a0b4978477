//! How `spherode` ends: its exit codes and the one line an error prints.
//!
//! | code | meaning |
//! | --- | --- |
//! | 0 | done; also when stdout's reader went away (`spherode stages \| head -1`), as ripgrep does |
//! | 1 | an error, printed as `error: ...` on stderr |
//! | 3 | `spherode view` found no display to open its window on |
//! | 130 | interrupted by Ctrl-C (128 + SIGINT) after saving what it could (a checkpoint) |

use crate::out::StdoutError;
use std::fmt;
use std::process::ExitCode;

/// Exit code of an interrupted command, the shell's 128 + SIGINT.
pub const INTERRUPTED: u8 = 130;

/// The command was stopped by Ctrl-C; the message says what was kept and how to go on.
#[derive(Debug)]
pub struct Interrupted(pub String);

impl fmt::Display for Interrupted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Interrupted {}

/// Exit code of `spherode view` on a machine without a display.
pub const NO_DISPLAY: u8 = 3;

/// No window can be opened; the message says what to run instead.
#[derive(Debug)]
pub struct NoDisplay(pub String);

impl fmt::Display for NoDisplay {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NoDisplay {}

/// Prints what `result` calls for on stderr and returns the exit code.
pub fn report(result: anyhow::Result<()>) -> ExitCode {
    let Err(e) = result else {
        return ExitCode::SUCCESS;
    };
    if let Some(i) = e.downcast_ref::<Interrupted>() {
        eprintln!("{i}");
        return ExitCode::from(INTERRUPTED);
    }
    if let Some(d) = e.downcast_ref::<NoDisplay>() {
        eprintln!("error: {d}");
        return ExitCode::from(NO_DISPLAY);
    }
    let closed = e.chain().any(|c| {
        c.downcast_ref::<StdoutError>()
            .is_some_and(StdoutError::is_broken_pipe)
    });
    if closed {
        return ExitCode::SUCCESS;
    }
    eprintln!("error: {}", message(&e));
    ExitCode::FAILURE
}

/// The error and its causes joined by `: `, each piece once: a cause whose text the previous
/// piece already contains is left out (`Error::Io` shows its `io::Error` in its own message
/// and again as its source), and a cause that repeats the previous piece and adds to it
/// replaces it (a context naming a file, then an error that starts with that file).
pub fn message(e: &anyhow::Error) -> String {
    spherode_core::error::chain_message(e.as_ref())
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[derive(Debug)]
    struct WithSource(std::io::Error);
    impl fmt::Display for WithSource {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "x.ron: {}", self.0)
        }
    }
    impl std::error::Error for WithSource {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    fn not_found() -> std::io::Error {
        std::io::Error::from(std::io::ErrorKind::NotFound)
    }

    #[test]
    fn an_os_error_is_printed_once() {
        let e = anyhow::Error::new(WithSource(not_found()));
        let m = message(&e);
        assert_eq!(m.matches(&not_found().to_string()).count(), 1, "{m}");
        assert!(m.starts_with("x.ron: "), "{m}");
    }

    #[test]
    fn context_that_the_cause_repeats_is_shown_once() {
        let e = Err::<(), _>(WithSource(not_found()))
            .context("x.ron")
            .unwrap_err();
        assert_eq!(message(&e), format!("x.ron: {}", not_found()));
    }

    #[test]
    fn distinct_causes_are_all_kept() {
        let e = Err::<(), _>(not_found())
            .context("reading mesh")
            .context("variant a")
            .unwrap_err();
        assert_eq!(
            message(&e),
            format!("variant a: reading mesh: {}", not_found())
        );
    }
}
