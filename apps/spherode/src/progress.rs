//! Progress that suits where stderr goes: a bar on a terminal, one plain line every few
//! seconds (elapsed time, the caller's figures, ETA) in a log or a pipe, nothing with `-q`.
//!
//! indicatif draws nothing when stderr is not a terminal, so a run under `nohup`, CI or
//! `2> log` would otherwise say nothing for hours. `SPHERODE_PROGRESS_SECONDS` sets the
//! interval between lines (default 5; 0 prints at every update).

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Seconds between progress lines off a terminal, unless `SPHERODE_PROGRESS_SECONDS` says.
const DEFAULT_LINE_SECONDS: f64 = 5.0;

/// Progress over `len` units, drawn as the situation allows.
pub struct Progress {
    len: u64,
    pos: u64,
    draw: Draw,
}

enum Draw {
    Hidden,
    Bar {
        bar: ProgressBar,
        last: Option<Instant>,
    },
    Lines {
        label: String,
        start: Instant,
        every: Duration,
        last: Instant,
        /// Print `pos/len`; off where units mean nothing to a reader (per-mille of a run).
        counts: bool,
    },
}

/// How often a bar's message is rebuilt while its position stays: a human cannot read
/// faster, and the message may cost a format per call.
const BAR_REFRESH: Duration = Duration::from_millis(100);

impl Progress {
    /// Progress over `len` units: hidden when `quiet`, a bar drawn with `template` on a
    /// terminal, else lines that start with `label` (and show `pos/len` when `counts`).
    pub fn new(len: u64, quiet: bool, template: &str, label: &str, counts: bool) -> Self {
        let draw = if quiet {
            Draw::Hidden
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(len);
            bar.set_style(
                ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            Draw::Bar { bar, last: None }
        } else {
            let now = Instant::now();
            Draw::Lines {
                label: label.to_string(),
                start: now,
                every: line_interval(),
                last: now,
                counts,
            }
        };
        Progress { len, pos: 0, draw }
    }

    /// Moves to `pos` (of `len`); `message` is built only when it will be shown.
    pub fn update(&mut self, pos: u64, message: impl FnOnce() -> String) {
        self.pos = pos.min(self.len);
        let fraction = if self.len > 0 {
            self.pos as f64 / self.len as f64
        } else {
            1.0
        };
        match &mut self.draw {
            Draw::Hidden => {}
            Draw::Bar { bar, last } => {
                let moved = bar.position() != self.pos;
                if moved || last.is_none_or(|t| t.elapsed() >= BAR_REFRESH) {
                    *last = Some(Instant::now());
                    bar.set_position(self.pos);
                    bar.set_message(message());
                }
            }
            Draw::Lines {
                label,
                start,
                every,
                last,
                counts,
            } => {
                if last.elapsed() < *every {
                    return;
                }
                *last = Instant::now();
                let elapsed = start.elapsed().as_secs_f64();
                let eta = if fraction > 0.0 {
                    clock(elapsed * (1.0 - fraction) / fraction)
                } else {
                    "?".into()
                };
                let done = if *counts {
                    format!("{}/{} ", self.pos, self.len)
                } else {
                    String::new()
                };
                eprintln!(
                    "[{}] {label}: {done}{:.0}% {}, ETA {eta}",
                    clock(elapsed),
                    100.0 * fraction,
                    message()
                );
            }
        }
    }

    /// One unit more, with `message`.
    pub fn inc(&mut self, message: impl FnOnce() -> String) {
        self.update(self.pos + 1, message);
    }

    /// Removes a bar (lines stay: they are a log).
    pub fn finish(self) {
        if let Draw::Bar { bar, .. } = self.draw {
            bar.finish_and_clear();
        }
    }
}

/// `SPHERODE_PROGRESS_SECONDS`, when it is a number ≥ 0, else the default.
fn line_interval() -> Duration {
    let secs = std::env::var("SPHERODE_PROGRESS_SECONDS")
        .ok()
        .and_then(|s| s.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0)
        .unwrap_or(DEFAULT_LINE_SECONDS);
    Duration::from_secs_f64(secs)
}

/// `hh:mm:ss`.
pub fn clock(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_reads_hours_minutes_seconds() {
        assert_eq!(clock(0.0), "00:00:00");
        assert_eq!(clock(61.4), "00:01:01");
        assert_eq!(clock(3725.0), "01:02:05");
        assert_eq!(clock(-3.0), "00:00:00");
    }
}
