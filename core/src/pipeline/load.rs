//! Reading pipeline files: RON with `implicit_some`, errors with file:line:column and the key
//! path, and file paths resolved against the pipeline's folder.

use super::paths::{pipeline_dir, resolve_paths};
use super::Pipeline;
use crate::error::{Error, Location, Result};
use ron::extensions::Extensions;
use std::path::Path;

/// Reads and parses a pipeline file; errors carry file:line:column and the key path.
///
/// Relative paths in it (meshes, plugins) are taken from the file's folder and made absolute,
/// so `spherode run pipelines/x.ron` means the same files from any working folder and the
/// resolved pipeline written beside a run's outputs loads again from there.
pub fn load_pipeline(path: &Path) -> Result<Pipeline> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut pipeline = parse_pipeline(&text, path)?;
    resolve_paths(&mut pipeline, &pipeline_dir(path));
    Ok(pipeline)
}

/// Parses pipeline RON text; `file` names it in errors. Paths stay as written (there is no
/// folder to resolve them against); [`load_pipeline`] resolves them.
///
/// `implicit_some` is on, so an optional section is written `render: (...)` as well as
/// `render: Some((...))`.
pub fn parse_pipeline(text: &str, file: &Path) -> Result<Pipeline> {
    let spanned = |e: ron::error::SpannedError| {
        Error::parse(
            Location::at(file, e.position.line, Some(e.position.col)),
            e.code.to_string(),
        )
    };
    let options = ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME);
    let mut de = ron::Deserializer::from_str_with_options(text, &options).map_err(spanned)?;
    match serde_path_to_error::deserialize::<_, Pipeline>(&mut de) {
        Ok(p) => {
            de.end().map_err(|e| spanned(de.span_error(e)))?;
            Ok(p)
        }
        Err(e) => {
            let key = e.path().to_string();
            let inner = de.span_error(e.into_inner());
            let mut message = if key.is_empty() || key == "." {
                inner.code.to_string()
            } else {
                format!("at `{}`: {}", crate::error::quote(&key), inner.code)
            };
            // Kernel roles take a name or a stage, so a bare word there fails with what a
            // role takes rather than as "Expected string"; the fix is the same.
            let wants_string = inner.code == ron::Error::ExpectedString
                || inner
                    .code
                    .to_string()
                    .contains(super::sph::KERNEL_CHOICE_EXPECTED);
            if let Some(hint) = wants_string
                .then(|| quote_hint(text, inner.position))
                .flatten()
            {
                message.push_str(&hint);
            }
            Err(Error::parse(
                Location::at(file, inner.position.line, Some(inner.position.col)),
                message,
            ))
        }
    }
}

/// Choices and stage names are quoted strings; a bare word where one is expected is the
/// usual slip, so the message shows the fix with the user's own word. `None` when the value
/// at `at` is not a bare word (a number, a tuple), where quoting is not the fix.
fn quote_hint(text: &str, at: ron::error::Position) -> Option<String> {
    let line = text.lines().nth(at.line.saturating_sub(1)).unwrap_or("");
    let from = line
        .char_indices()
        .nth(at.col.saturating_sub(1))
        .map_or(line.len(), |(i, _)| i);
    let is_word = |c: char| c.is_alphanumeric() || c == '_' || c == '.';
    let start = line[..from]
        .rfind(|c: char| !is_word(c))
        .map_or(0, |i| i + 1);
    let end = line[start..]
        .find(|c: char| !is_word(c))
        .map_or(line.len(), |i| start + i);
    let word = &line[start..end];
    word.starts_with(|c: char| c.is_alphabetic())
        .then(|| format!("; quote the choice: \"{}\"", crate::error::quote(word)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::FluidBlock;

    fn err(text: &str) -> String {
        parse_pipeline(text, Path::new("p.ron"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn round_trips_through_ron() {
        let mut p = Pipeline::default();
        p.scene.fluid.push(FluidBlock::default());
        p.render = Some(Default::default());
        let back = parse_pipeline(&p.to_ron(), Path::new("x.ron")).unwrap();
        assert_eq!(back, p);
    }

    #[test]
    fn syntax_errors_name_line_and_column() {
        let e = err("(\n  name: \"x\",\n  seed: 1\n");
        assert!(e.starts_with("p.ron:4:1:"), "{e}");
    }

    #[test]
    fn type_errors_name_the_key_path() {
        let e = err("(\n  name: \"x\",\n  scene: (\n    spacing: \"big\",\n  ),\n)");
        assert!(e.starts_with("p.ron:4:"), "{e}");
        assert!(e.contains("scene.spacing"), "{e}");
    }

    #[test]
    fn unknown_keys_are_refused_with_position() {
        let e = err("(\n  sph: (\n    viscosty: 0.1,\n  ),\n)");
        assert!(e.starts_with("p.ron:3:"), "{e}");
        assert!(e.contains("viscosty"), "{e}");
    }

    #[test]
    fn optional_sections_need_no_some() {
        let bare = "(render: (width: 64), run: (max_steps: 5), sample: (mesh: \"m.obj\"))";
        let wrapped = "(render: Some((width: 64)), run: (max_steps: Some(5)), \
                       sample: Some((mesh: \"m.obj\")))";
        let a = parse_pipeline(bare, Path::new("a.ron")).unwrap();
        let b = parse_pipeline(wrapped, Path::new("b.ron")).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.render.as_ref().map(|r| r.width), Some(64));
        assert_eq!(a.run.max_steps, Some(5));
        let none = parse_pipeline("(render: None)", Path::new("n.ron")).unwrap();
        assert_eq!(none.render, None);
    }

    #[test]
    fn a_bare_choice_gets_a_quoting_hint() {
        let e = err("(\n  sph: (\n    neighbor_search: (kind: sorted_grid),\n  ),\n)");
        assert!(e.starts_with("p.ron:3:"), "{e}");
        assert!(e.contains("sph.neighbor_search.kind"), "{e}");
        assert!(e.contains("quote the choice: \"sorted_grid\""), "{e}");
        let e = err("(sph: (backend: wgpu))");
        assert!(e.contains("quote the choice: \"wgpu\""), "{e}");
        let e = err("(sph: (kernels: (pressure: spiky)))");
        assert!(e.contains("quote the choice: \"spiky\""), "{e}");
        let e = err("(name: 5)");
        assert!(e.contains("Expected string") && !e.contains("quote"), "{e}");
        // A kernel role says what it takes; a stage spec there still parses.
        let e = err("(sph: (kernels: (density: 3)))");
        assert!(
            e.contains("sph.kernels.density") && e.contains("kind:"),
            "{e}"
        );
        let p = parse_pipeline(
            "(sph: (kernels: (density: (kind: \"poly6\"))))",
            Path::new("k.ron"),
        )
        .unwrap();
        assert_eq!(p.sph.kernels.density.kind(), "poly6");
    }

    #[test]
    fn bad_choice_lists_valid_ones() {
        let e = err("(sph: (backend: \"cuda\"))");
        assert!(e.contains("cpu, wgpu"), "{e}");
    }
}
