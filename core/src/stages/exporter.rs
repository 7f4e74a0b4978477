use crate::error::Result;
use crate::frame::Frame;
use std::path::Path;

/// Writes a frame's particles to disk in some format, atomically.
pub trait Exporter: Send + Sync {
    /// The registered name.
    fn name(&self) -> &str;
    /// Writes `frame` under the output directory `dir`.
    fn write(&mut self, frame: &Frame, dir: &Path) -> Result<()>;
}
