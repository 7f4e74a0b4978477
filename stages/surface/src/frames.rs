//! Meshes for a run's frames: which particles make a surface, where each mesh goes, and the
//! writer that `spherode run` (through `export.surface`) and `spherode surface RUN_DIR`
//! share, so both name and build the files the same way.

use crate::{mesh_io, SurfaceKind, SurfaceReconstructor};
use glam::Vec3;
use spherode_core::pipeline::{SurfaceExport, SurfaceFormat};
use spherode_core::{Error, Mesh, Particles, Phase, Registry, Result};
use std::path::{Path, PathBuf};

/// The folder of a run's meshes, beside `particles/`.
pub const SURFACE_DIR: &str = "surface";

/// The phases a surface can be made of, as `spherode surface --phase` names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfacePhase {
    /// The fluid.
    Fluid,
    /// The solid particles (what erosion has left of the solids).
    Solid,
}

impl SurfacePhase {
    /// The particle phase it selects.
    pub fn phase(self) -> Phase {
        match self {
            SurfacePhase::Fluid => Phase::Fluid,
            SurfacePhase::Solid => Phase::Solid,
        }
    }

    /// `frame_00012.obj` for the fluid, `solid_00012.obj` for the solid: one prefix per
    /// object, so Blender's and ParaView's sequence readers find each series by name.
    pub fn file_name(self, index: usize, format: SurfaceFormat) -> String {
        let prefix = match self {
            SurfacePhase::Fluid => "frame",
            SurfacePhase::Solid => "solid",
        };
        format!("{prefix}_{index:05}.{}", format.extension())
    }
}

impl std::str::FromStr for SurfacePhase {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "fluid" => Ok(SurfacePhase::Fluid),
            "solid" => Ok(SurfacePhase::Solid),
            other => Err(format!("unknown phase '{other}'; known: fluid, solid")),
        }
    }
}

/// Positions of the particles of `phase`.
pub fn positions_of(particles: &Particles, phase: Phase) -> Vec<Vec3> {
    (0..particles.len())
        .filter(|&i| particles.phase[i] == phase)
        .map(|i| particles.position[i].into())
        .collect()
}

/// What [`SurfaceWriter::write_frame`] wrote for one mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct WrittenMesh {
    /// The file.
    pub path: PathBuf,
    /// Particles it was made from.
    pub particles: usize,
    /// Its vertices.
    pub vertices: usize,
    /// Its triangles.
    pub triangles: usize,
    /// Seconds the reconstruction took (writing excluded).
    pub seconds: f64,
}

/// A reconstructor and what to make with it per frame.
pub struct SurfaceWriter {
    reconstructor: Box<dyn SurfaceReconstructor>,
    /// File format.
    pub format: SurfaceFormat,
    /// Phases meshed, in order.
    pub phases: Vec<SurfacePhase>,
}

impl SurfaceWriter {
    /// A writer that meshes `phases` with `reconstructor`.
    pub fn new(
        reconstructor: Box<dyn SurfaceReconstructor>,
        format: SurfaceFormat,
        phases: Vec<SurfacePhase>,
    ) -> Self {
        SurfaceWriter {
            reconstructor,
            format,
            phases,
        }
    }

    /// The writer a pipeline's `export.surface` asks for, its reconstructor from `reg`.
    pub fn from_settings(s: &SurfaceExport, reg: &Registry) -> Result<Self> {
        let reconstructor =
            reg.create::<SurfaceKind>(&s.reconstructor.kind, &s.reconstructor.params)?;
        let mut phases = Vec::new();
        if s.fluid {
            phases.push(SurfacePhase::Fluid);
        }
        if s.solid {
            phases.push(SurfacePhase::Solid);
        }
        Ok(SurfaceWriter::new(reconstructor, s.format, phases))
    }

    /// The reconstructor's registered name.
    pub fn name(&self) -> &str {
        self.reconstructor.name()
    }

    /// Reconstructs `positions` (particles `spacing` apart).
    pub fn mesh(&mut self, positions: &[Vec3], spacing: f32) -> Result<Mesh> {
        self.reconstructor.reconstruct(positions, spacing)
    }

    /// Meshes each phase of `particles` that has particles (the fluid always, so a series
    /// has no holes) and writes `dir/<phase file name>`; returns what it wrote.
    pub fn write_frame(
        &mut self,
        particles: &Particles,
        spacing: f32,
        index: usize,
        dir: &Path,
    ) -> Result<Vec<WrittenMesh>> {
        let mut written = Vec::new();
        for phase in self.phases.clone() {
            let positions = positions_of(particles, phase.phase());
            if positions.is_empty() && phase == SurfacePhase::Solid {
                continue;
            }
            let path = dir.join(phase.file_name(index, self.format));
            written.push(self.write_one(&positions, spacing, &path)?);
        }
        Ok(written)
    }

    /// Meshes `positions` and writes the mesh to `path`.
    pub fn write_one(
        &mut self,
        positions: &[Vec3],
        spacing: f32,
        path: &Path,
    ) -> Result<WrittenMesh> {
        let t0 = std::time::Instant::now();
        let mesh = self.mesh(positions, spacing)?;
        let seconds = t0.elapsed().as_secs_f64();
        mesh_io::write_mesh(path, &mesh, self.format)?;
        Ok(WrittenMesh {
            path: path.to_path_buf(),
            particles: positions.len(),
            vertices: mesh.positions.len(),
            triangles: mesh.triangles.len(),
            seconds,
        })
    }
}

/// A run's particle snapshots, `particles/frame_NNNNN.ply`, as (frame index, path) in frame
/// order. Fails when `run_dir` has none.
pub fn particle_frames(run_dir: &Path) -> Result<Vec<(usize, PathBuf)>> {
    let dir = run_dir.join("particles");
    if !dir.is_dir() {
        return Err(Error::Input(format!(
            "{}: no particle snapshots here (no particles/ folder); give a run folder or a PLY file",
            run_dir.display()
        )));
    }
    let entries = std::fs::read_dir(&dir).map_err(|e| Error::io(&dir, e))?;
    let mut frames = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| Error::io(&dir, e))?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let index = name
            .strip_prefix("frame_")
            .and_then(|s| s.strip_suffix(".ply"))
            .and_then(|s| s.parse::<usize>().ok());
        if let Some(index) = index {
            frames.push((index, entry.path()));
        }
    }
    if frames.is_empty() {
        return Err(Error::Input(format!(
            "{}: no particle snapshots (frame_NNNNN.ply); was the run made with export.ply on?",
            dir.display()
        )));
    }
    frames.sort();
    Ok(frames)
}

/// The typical distance between neighbouring points: the median nearest-neighbour distance
/// over up to 20,000 of them (spread evenly through the list), found on a grid. `None` for
/// fewer than two distinct points. A cloud without a pipeline gets its spacing from this.
pub fn estimate_spacing(points: &[Vec3]) -> Option<f32> {
    use std::collections::HashMap;
    if points.len() < 2 {
        return None;
    }
    let (lo, hi) = points.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let size = (hi - lo).max(Vec3::splat(1e-12));
    // A cell that holds a few points of a volume fill; a surface sample lands closer.
    let mut cell = (size.x * size.y * size.z / points.len() as f32).cbrt() * 2.0;
    if !(cell.is_finite() && cell > 0.0) {
        cell = size.max_element() / (points.len() as f32).sqrt();
    }
    for _ in 0..8 {
        let key = |p: Vec3| ((p - lo) / cell).floor().as_ivec3();
        let mut grid: HashMap<glam::IVec3, Vec<u32>> = HashMap::new();
        for (i, p) in points.iter().enumerate() {
            grid.entry(key(*p)).or_default().push(i as u32);
        }
        let step = (points.len() / 20_000).max(1);
        let mut found: Vec<f32> = Vec::new();
        for i in (0..points.len()).step_by(step) {
            let p = points[i];
            let k = key(p);
            let mut best = f32::MAX;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let Some(cellpts) = grid.get(&(k + glam::IVec3::new(dx, dy, dz))) else {
                            continue;
                        };
                        for &j in cellpts {
                            let d = points[j as usize].distance(p);
                            if j as usize != i && d > 0.0 && d < best {
                                best = d;
                            }
                        }
                    }
                }
            }
            if best <= cell {
                found.push(best);
            }
        }
        // Most points should find a neighbour within one cell; else the cells are too small.
        if found.len() * 2 >= points.len().div_ceil(step) {
            found.sort_by(f32::total_cmp);
            return Some(found[found.len() / 2]);
        }
        cell *= 2.0;
    }
    None
}
