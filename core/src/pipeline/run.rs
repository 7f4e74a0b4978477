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
}

impl Default for ExportSettings {
    fn default() -> Self {
        ExportSettings {
            ply: true,
            ascii: false,
            vtk: false,
            skip_boundary: true,
            every: 1,
        }
    }
}
