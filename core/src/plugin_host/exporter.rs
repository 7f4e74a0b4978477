//! A plugin exporter seen as a core [`Exporter`].

use super::call::{call, plugin_error, Handle};
use super::views::PackedParticles;
use crate::error::Result;
use crate::frame::Frame;
use crate::stages::Exporter;
use spherode_plugin_abi::{ExporterVTable, FrameC};
use std::ffi::CString;
use std::path::Path;

/// An exporter living in a plugin: one call per frame with the whole particle arrays lent.
/// The plugin writes its own files (to a temporary name, then renamed, by convention).
pub struct ForeignExporter {
    handle: Handle,
    vt: &'static ExporterVTable,
    packed: PackedParticles,
}

impl ForeignExporter {
    /// Creates the stage `name` from `vt` with `params`.
    pub(crate) fn create(
        path: &Path,
        name: &str,
        vt: &'static ExporterVTable,
        params: &ron::Value,
    ) -> Result<Self> {
        let handle = Handle::create(path, name, vt.create, vt.destroy, params)?;
        Ok(ForeignExporter {
            handle,
            vt,
            packed: PackedParticles::default(),
        })
    }
}

impl Exporter for ForeignExporter {
    fn name(&self) -> &str {
        &self.handle.name
    }

    fn write(&mut self, frame: &Frame, dir: &Path) -> Result<()> {
        let (path, name) = (&self.handle.path, &self.handle.name);
        let text = dir.to_str().ok_or_else(|| {
            plugin_error(
                path,
                format!("{name}: the output folder {} is not UTF-8", dir.display()),
            )
        })?;
        let text = CString::new(text)
            .map_err(|_| plugin_error(path, format!("{name}: the output folder has a NUL byte")))?;
        std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
        let particles = self.packed.view(frame.particles, path, name)?;
        let c = FrameC {
            index: frame.index as u64,
            time: frame.time,
            steps: frame.steps,
            spacing: frame.spacing,
            particles,
        };
        let f = self.vt.write;
        // SAFETY: live handle used through &mut self; the frame's arrays and the folder string
        // are alive and unchanged for the call.
        call(path, name, "write", |e, l| unsafe {
            f(self.handle.ptr, &c, text.as_ptr(), e, l)
        })?;
        Ok(())
    }
}
