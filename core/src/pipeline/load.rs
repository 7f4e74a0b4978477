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
