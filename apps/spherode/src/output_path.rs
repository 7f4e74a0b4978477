//! The `-o` file of `sample` and `render`, checked before any work so that a bad path fails
//! at once and nothing is written: not the input itself, not a folder (`-o dir/`), and not an
//! existing node other than a regular file (`/dev/null`, a folder, a fifo), which the
//! temporary-file-and-rename write would otherwise replace.

use spherode_core::atomic_file::check_target;
use std::path::Path;

/// Refuses `output` when it is `input` (the same file after resolving links and `..`) or
/// cannot be written as a regular file.
pub fn check(output: &Path, input: &Path) -> anyhow::Result<()> {
    if let (Ok(o), Ok(i)) = (std::fs::canonicalize(output), std::fs::canonicalize(input)) {
        if o == i {
            anyhow::bail!(
                "{}: the output is the input file {}; writing it would replace the input, so give another name with -o",
                output.display(),
                input.display()
            );
        }
    }
    check_target(output)?;
    Ok(())
}
