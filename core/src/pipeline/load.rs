use super::Pipeline;
use crate::error::{Error, Location, Result};
use std::path::Path;

/// Reads and parses a pipeline file; errors carry file:line:column and the key path.
pub fn load_pipeline(path: &Path) -> Result<Pipeline> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_pipeline(&text, path)
}

/// Parses pipeline RON text; `file` names it in errors.
pub fn parse_pipeline(text: &str, file: &Path) -> Result<Pipeline> {
    let spanned = |e: ron::error::SpannedError| {
        Error::parse(
            Location::at(file, e.position.line, Some(e.position.col)),
            e.code.to_string(),
        )
    };
    let mut de = ron::Deserializer::from_str(text).map_err(spanned)?;
    match serde_path_to_error::deserialize::<_, Pipeline>(&mut de) {
        Ok(p) => {
            de.end().map_err(|e| spanned(de.span_error(e)))?;
            Ok(p)
        }
        Err(e) => {
            let key = e.path().to_string();
            let inner = de.span_error(e.into_inner());
            let message = if key.is_empty() || key == "." {
                inner.code.to_string()
            } else {
                format!("at `{key}`: {}", inner.code)
            };
            Err(Error::parse(
                Location::at(file, inner.position.line, Some(inner.position.col)),
                message,
            ))
        }
    }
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
    fn bad_choice_lists_valid_ones() {
        let e = err("(sph: (backend: \"cuda\"))");
        assert!(e.contains("cpu, wgpu"), "{e}");
    }
}
