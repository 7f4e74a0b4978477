//! The registered frame exporters: `ply` and `vtk`.

use crate::particles_ply::write_particles_ply;
use crate::pvd::PvdSeries;
use crate::vtk::write_particles_vtp;
use spherode_core::registry::{parse_params, ExporterKind};
use spherode_core::{Exporter, Frame, Registry, Result};
use std::path::{Path, PathBuf};

/// Settings shared by both exporters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SnapshotParams {
    /// ASCII instead of binary.
    pub ascii: bool,
    /// Leave wall particles out (they never move, and they dominate small scenes).
    pub skip_boundary: bool,
}

impl Default for SnapshotParams {
    fn default() -> Self {
        SnapshotParams {
            ascii: false,
            skip_boundary: true,
        }
    }
}

/// Writes `<dir>/particles/frame_{index:05}.ply`.
#[derive(Debug, Clone, Copy, Default)]
pub struct PlyExporter {
    /// Settings.
    pub params: SnapshotParams,
}

impl PlyExporter {
    /// Where frame `index` goes under `dir`.
    pub fn path(dir: &Path, index: usize) -> PathBuf {
        dir.join("particles").join(format!("frame_{index:05}.ply"))
    }
}

impl Exporter for PlyExporter {
    fn name(&self) -> &str {
        "ply"
    }

    fn write(&mut self, frame: &Frame, dir: &Path) -> Result<()> {
        let path = Self::path(dir, frame.index);
        write_particles_ply(
            &path,
            frame.particles,
            self.params.ascii,
            self.params.skip_boundary,
        )
    }
}

/// Writes `<dir>/vtk/frame_{index:05}.vtp` for ParaView, and `<dir>/vtk/particles.pvd`, the
/// collection that lists every frame so far with its simulated time.
#[derive(Debug, Clone, Default)]
pub struct VtkExporter {
    /// Settings (`ascii: false` is appended raw binary).
    pub params: SnapshotParams,
    /// The collection, opened at the first frame (picking up a resumed run's earlier frames).
    series: Option<PvdSeries>,
}

impl VtkExporter {
    /// An exporter with these settings.
    pub fn new(params: SnapshotParams) -> Self {
        VtkExporter {
            params,
            series: None,
        }
    }

    /// Where frame `index` goes under `dir`.
    pub fn path(dir: &Path, index: usize) -> PathBuf {
        dir.join("vtk").join(format!("frame_{index:05}.vtp"))
    }

    /// The collection under `dir`: open this in ParaView to get the whole run.
    pub fn series_path(dir: &Path) -> PathBuf {
        dir.join("vtk").join("particles.pvd")
    }
}

impl Exporter for VtkExporter {
    fn name(&self) -> &str {
        "vtk"
    }

    fn write(&mut self, frame: &Frame, dir: &Path) -> Result<()> {
        let path = Self::path(dir, frame.index);
        write_particles_vtp(
            &path,
            frame.particles,
            frame.time,
            self.params.ascii,
            self.params.skip_boundary,
        )?;
        let pvd = Self::series_path(dir);
        let series = match &mut self.series {
            Some(s) if s.path() == pvd => s,
            slot => slot.insert(PvdSeries::open(&pvd)?),
        };
        let file = path.file_name().expect("frame paths have a file name");
        series.add(frame.time, &file.to_string_lossy())
    }
}

/// Registers `ply` and `vtk` under kind `exporter`.
pub fn register_builtin(reg: &mut Registry) {
    reg.builtin::<ExporterKind>(
        "ply",
        "particle snapshots as PLY (x y z vx vy vz density pressure eroded_depth phase id) in particles/",
        |params| {
            let params = parse_params::<SnapshotParams>("exporter", "ply", params)?;
            Ok(Box::new(PlyExporter { params }))
        },
    );
    reg.builtin::<ExporterKind>(
        "vtk",
        "particle snapshots as VTK XML PolyData (.vtp) in vtk/, with a particles.pvd series for ParaView",
        |params| {
            let params = parse_params::<SnapshotParams>("exporter", "vtk", params)?;
            Ok(Box::new(VtkExporter::new(params)))
        },
    );
}
