//! The output folder of `spherode run`: where it is, and whether a run may write there.
//!
//! Without `--out` a run writes to `out/<name>`, so the pipeline's `name` must be one plain
//! folder name that stays inside `out/`. A folder that already holds something is used only
//! when it is a run of this same pipeline (its `pipeline.ron` is the one this run would
//! write, so `--resume` could continue it and a fresh run rewrites the same files); anything
//! else is refused, so two runs' frames are never mixed and no one's files are overwritten,
//! unless `--force` asks to empty it first.

use anyhow::Context;
use spherode_core::atomic_file::describe;
use spherode_core::pipeline::pipeline_files;
use spherode_core::Pipeline;
use spherode_run::checkpoint;
use std::path::{Component, Path, PathBuf};

/// The resolved pipeline a run writes beside its outputs (what `--resume` reads).
pub const PIPELINE_FILE: &str = "pipeline.ron";

/// `out/<name>`, refused when `name` is not one plain folder name (`../x`, `a/b`, `.`, an
/// absolute path), which would put the outputs outside `out/`.
pub fn default_for(p: &Pipeline) -> anyhow::Result<PathBuf> {
    let mut parts = Path::new(&p.name).components();
    let plain = matches!(
        (parts.next(), parts.next()),
        (Some(Component::Normal(n)), None) if n == p.name.as_str()
    );
    if !plain {
        anyhow::bail!(
            "pipeline name {:?} cannot name a folder under out/ (it must be one plain name, without '/', '.' or '..'); change `name` (--set name=...) or give --out DIR",
            p.name
        );
    }
    Ok(PathBuf::from("out").join(&p.name))
}

/// Makes `dir` ready for a fresh run of `p` (whose resolved text is `ron`, loaded from
/// `pipeline_file`): creates it, or checks that what it holds is a run of the same pipeline,
/// or with `force` empties it. Writes nothing when it refuses.
pub fn prepare(
    dir: &Path,
    ron: &str,
    pipeline_file: &Path,
    p: &Pipeline,
    force: bool,
    quiet: bool,
) -> anyhow::Result<()> {
    match std::fs::metadata(dir) {
        Ok(meta) if !meta.is_dir() => anyhow::bail!(
            "{}: the output folder exists and is {}; give --out a folder",
            dir.display(),
            describe(&meta.file_type())
        ),
        Ok(_) if !is_empty(dir)? => {
            let same = std::fs::read_to_string(dir.join(PIPELINE_FILE)).is_ok_and(|t| t == ron);
            if force {
                check_clearable(dir, pipeline_file, p)?;
                clear(dir)?;
            } else if !same {
                anyhow::bail!(
                    "{}: the output folder is not empty and holds no run of this pipeline (its {PIPELINE_FILE} differs or is missing); give another --out, or --force to empty it first",
                    dir.display()
                );
            } else if !quiet && dir.join(checkpoint::FILE).exists() {
                eprintln!(
                    "note: {} holds a checkpoint of this pipeline; starting again from t = 0 (spherode run --resume {} continues it instead)",
                    dir.display(),
                    dir.display()
                );
            }
        }
        _ => {}
    }
    std::fs::create_dir_all(dir).with_context(|| format!("{}", dir.display()))
}

fn is_empty(dir: &Path) -> anyhow::Result<bool> {
    let mut entries = std::fs::read_dir(dir).with_context(|| format!("{}", dir.display()))?;
    Ok(entries.next().is_none())
}

/// Refuses to empty a folder that holds what the run or the user still needs: the folder
/// spherode runs in (or one above it), the home folder (or one above it), the pipeline file
/// or a file it names.
fn check_clearable(dir: &Path, pipeline_file: &Path, p: &Pipeline) -> anyhow::Result<()> {
    let canon = |path: &Path| std::fs::canonicalize(path).ok();
    let dir_c = canon(dir).with_context(|| format!("{}", dir.display()))?;
    let mut keep: Vec<(String, PathBuf)> = Vec::new();
    if let Ok(cwd) = std::env::current_dir() {
        keep.push(("the current folder".into(), cwd));
    }
    if let Some(home) = std::env::var_os("HOME").filter(|h| !h.is_empty()) {
        keep.push(("the home folder".into(), PathBuf::from(home)));
    }
    keep.push(("the pipeline file".into(), pipeline_file.to_path_buf()));
    for (key, path) in pipeline_files(p) {
        keep.push((format!("`{key}`"), path));
    }
    for (what, path) in keep {
        if canon(&path).is_some_and(|c| c.starts_with(&dir_c)) {
            anyhow::bail!(
                "{}: --force would delete {what} ({}), which is inside it; give another --out",
                dir.display(),
                path.display()
            );
        }
    }
    Ok(())
}

/// Removes everything inside `dir`, keeping `dir` itself (and not following links out of it).
fn clear(dir: &Path) -> anyhow::Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("{}", dir.display()))? {
        let entry = entry.with_context(|| format!("{}", dir.display()))?;
        let path = entry.path();
        let removed = if entry.file_type().is_ok_and(|t| t.is_dir()) {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
        removed.with_context(|| format!("--force: removing {}", path.display()))?;
    }
    Ok(())
}
