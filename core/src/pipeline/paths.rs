//! The files a pipeline names: meshes and plugin libraries.
//!
//! A path in a pipeline file means the same file whatever folder `spherode` runs in: relative
//! paths are taken from the pipeline file's folder, as an `#include` or a Makefile's paths
//! are, and made absolute, so the resolved pipeline a run writes beside its outputs names the
//! same files from there. One list ([`for_each_file`]) feeds both resolution and the check
//! that the files are there, so a new path key cannot be resolved but not checked.

use super::Pipeline;
use crate::error::{Error, Result};
use std::path::{Component, Path, PathBuf};

/// Calls `f` with the key path (`scene.solids[0].mesh`) and the value of every file key.
fn for_each_file(p: &mut Pipeline, mut f: impl FnMut(String, &mut PathBuf)) {
    for (i, path) in p.plugins.iter_mut().enumerate() {
        f(format!("plugins[{i}]"), path);
    }
    if let Some(sample) = p.sample.as_mut() {
        f("sample.mesh".into(), &mut sample.mesh);
    }
    for (i, solid) in p.scene.solids.iter_mut().enumerate() {
        f(format!("scene.solids[{i}].mesh"), &mut solid.mesh);
    }
}

/// Every file the pipeline names, with its key path, in schema order.
pub fn pipeline_files(p: &Pipeline) -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    for_each_file(&mut p.clone(), |key, path| out.push((key, path.clone())));
    out
}

/// Makes every relative file path in `p` relative to `dir` (a pipeline file's folder) and
/// absolute when `dir` is; empty paths stay empty so the physics check still reports them.
/// A plugin named by a bare name (no folder part) that is no file in `dir` is looked up in the
/// folders of `SPHERODE_PLUGIN_PATH` ([`crate::plugin_host::find_on_plugin_path`]).
pub fn resolve_paths(p: &mut Pipeline, dir: &Path) {
    for_each_file(p, |key, path| {
        if !path.as_os_str().is_empty() && path.is_relative() {
            let beside = join_clean(dir, path);
            *path = match key.starts_with("plugins[") && !beside.is_file() {
                true => crate::plugin_host::find_on_plugin_path(path).unwrap_or(beside),
                false => beside,
            };
        }
    });
}

/// The folder paths in the pipeline file at `file` are relative to: its parent, absolute and
/// without symbolic links where the file system says so.
pub fn pipeline_dir(file: &Path) -> PathBuf {
    let parent = file
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::canonicalize(parent)
        .or_else(|_| std::path::absolute(parent))
        .unwrap_or_else(|_| parent.to_path_buf())
}

/// `dir` joined with `rel`, with `rel`'s leading `.` and `..` applied to `dir` so messages show
/// `/repo/assets/spot.obj` rather than `/repo/pipelines/../assets/spot.obj`. Exact because
/// `dir` is canonical: none of the components popped is a symbolic link.
fn join_clean(dir: &Path, rel: &Path) -> PathBuf {
    let mut out = dir.to_path_buf();
    let mut rest = rel.components().peekable();
    while let Some(c) = rest.peek() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if out.parent().is_some() => {
                out.pop();
            }
            _ => break,
        }
        rest.next();
    }
    out.extend(rest);
    out
}

/// Checks that every file the pipeline names exists and can be read, so a run does not stop
/// minutes in at a missing mesh; the error names the key (`scene.solids[0].mesh`) and the file.
pub fn check_files(p: &Pipeline) -> Result<()> {
    for (key, path) in pipeline_files(p) {
        if path.as_os_str().is_empty() {
            return Err(Error::Invalid(format!("`{key}` names no file")));
        }
        let fail = |source: std::io::Error| Error::PipelineFile {
            key: key.clone(),
            path: path.clone(),
            source,
        };
        if path.is_dir() {
            return Err(fail(std::io::Error::new(
                std::io::ErrorKind::IsADirectory,
                "it is a folder, not a file",
            )));
        }
        std::fs::File::open(&path).map_err(fail)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{SampleSettings, SolidSpec};

    fn with_files() -> Pipeline {
        let mut p = Pipeline {
            plugins: vec!["libs/a.so".into(), "/abs/b.so".into()],
            sample: Some(SampleSettings {
                mesh: "./m.stl".into(),
                ..SampleSettings::default()
            }),
            ..Pipeline::default()
        };
        p.scene.solids = vec![
            SolidSpec {
                mesh: "../../assets/spot.obj".into(),
                ..SolidSpec::default()
            },
            SolidSpec::default(),
        ];
        p
    }

    #[test]
    fn relative_paths_join_the_folder_and_absolute_or_empty_ones_stay() {
        let mut p = with_files();
        resolve_paths(&mut p, Path::new("/repo/pipelines/demo"));
        let files: Vec<(String, PathBuf)> = pipeline_files(&p);
        let expect = [
            ("plugins[0]", "/repo/pipelines/demo/libs/a.so"),
            ("plugins[1]", "/abs/b.so"),
            ("sample.mesh", "/repo/pipelines/demo/m.stl"),
            ("scene.solids[0].mesh", "/repo/assets/spot.obj"),
            ("scene.solids[1].mesh", ""),
        ];
        let expect: Vec<(String, PathBuf)> = expect
            .iter()
            .map(|(k, v)| (k.to_string(), PathBuf::from(v)))
            .collect();
        assert_eq!(files, expect);
    }

    #[test]
    fn missing_files_are_named_with_their_key() {
        let mut p = Pipeline::default();
        p.scene.solids = vec![SolidSpec {
            mesh: "/nowhere/cow.obj".into(),
            ..SolidSpec::default()
        }];
        let e = check_files(&p).unwrap_err().to_string();
        assert!(
            e.contains("scene.solids[0].mesh") && e.contains("/nowhere/cow.obj"),
            "{e}"
        );
        p.scene.solids[0].mesh = std::env::temp_dir();
        let e = check_files(&p).unwrap_err().to_string();
        assert!(e.contains("folder"), "{e}");
        p.scene.solids[0].mesh = PathBuf::new();
        let e = check_files(&p).unwrap_err().to_string();
        assert!(e.contains("`scene.solids[0].mesh` names no file"), "{e}");
    }
}
