use super::StageSpec;
use serde::{Deserialize, Serialize};

/// How long to simulate and how often to write a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunSettings {
    /// Simulated seconds.
    pub duration: f64,
    /// Output frames per simulated second.
    pub fps: f64,
    /// Stop after this many steps even if `duration` is not reached.
    pub max_steps: Option<u64>,
    /// Write a checkpoint every this many frames (0: only on Ctrl-C).
    pub checkpoint_every: u32,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            duration: 1.0,
            fps: 30.0,
            max_steps: None,
            checkpoint_every: 0,
        }
    }
}

/// What is written per frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExportSettings {
    /// Binary PLY snapshots in `particles/`.
    pub ply: bool,
    /// ASCII instead of binary PLY.
    pub ascii: bool,
    /// VTK (.vtp) snapshots for ParaView in `vtk/`.
    pub vtk: bool,
    /// Leave boundary (wall) particles out of snapshots.
    pub skip_boundary: bool,
    /// Write snapshots every this many frames.
    pub every: u32,
    /// Surface meshes per frame (fluid, and the solid where the run has one) for Blender and
    /// ParaView, which render surfaces rather than particles; `None` writes none.
    pub surface: Option<SurfaceExport>,
    /// More exporters by registered name (a plugin's, e.g. `(kind: "csv.particles")`),
    /// each called every `every` frames with the run's output folder.
    pub exporters: Vec<super::StageSpec>,
}

impl Default for ExportSettings {
    fn default() -> Self {
        ExportSettings {
            ply: true,
            ascii: false,
            vtk: false,
            skip_boundary: true,
            every: 1,
            surface: None,
            exporters: Vec::new(),
        }
    }
}

crate::string_enum! {
    /// File format of a reconstructed surface mesh.
    pub enum SurfaceFormat {
        /// Wavefront OBJ (`v`, `vn`, `f a//a ...`): Blender, ParaView and MeshLab open it.
        #[default]
        Obj => "obj",
        /// Binary little-endian PLY with `nx ny nz` per vertex: smaller and faster to read.
        Ply => "ply",
    }
}

impl SurfaceFormat {
    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        self.as_str()
    }
}

/// `export.surface`: which reconstructor turns each frame's particles into a mesh, and for
/// which phases. Meshes go to `surface/frame_NNNNN.<ext>` (fluid) and
/// `surface/solid_NNNNN.<ext>` (the solid, as erosion leaves it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceExport {
    /// The reconstructor (kind `surface`; `spherode stages` lists them).
    pub reconstructor: StageSpec,
    /// OBJ or PLY.
    pub format: SurfaceFormat,
    /// Mesh the fluid.
    pub fluid: bool,
    /// Mesh the solid particles too, in frames that have any.
    pub solid: bool,
}

impl Default for SurfaceExport {
    fn default() -> Self {
        SurfaceExport {
            reconstructor: StageSpec::named("splashsurf"),
            format: SurfaceFormat::Obj,
            fluid: true,
            solid: true,
        }
    }
}
