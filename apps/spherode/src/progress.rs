//! Progress bars that vanish with `-q` and never clutter a pipe.

use indicatif::{ProgressBar, ProgressStyle};

/// A bar over `len` units with a message slot; hidden when `quiet`.
pub fn bar(len: u64, quiet: bool, template: &str) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template(template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb
}
