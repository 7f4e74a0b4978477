//! The safe traits of the output stages (ABI 2): exporters, renderers, surface
//! reconstructors.

use crate::tables_output::{CameraC, LightingC};
use crate::traits_step::ParticlesRef;
use std::ffi::CStr;
use std::path::Path;

/// An output frame, borrowed for one call.
#[derive(Debug, Clone, Copy)]
pub struct FrameRef<'a> {
    /// Output frame number (0-based).
    pub index: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Solver steps so far.
    pub steps: u64,
    /// Particle spacing (m).
    pub spacing: f32,
    /// The particles, walls included.
    pub particles: ParticlesRef<'a>,
}

/// A frame exporter. `&mut self` so it can keep state between frames (an index file).
pub trait PluginExporter: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the exporter from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Writes `frame` under `dir` (which exists). Write to a temporary name and rename, so a
    /// killed run leaves no torn file.
    fn write(&mut self, frame: &FrameRef<'_>, dir: &Path) -> Result<(), String>;
}

/// Splats to draw, borrowed for one call (every slice has the same length).
#[derive(Debug, Clone, Copy)]
pub struct SplatsRef<'a> {
    /// Disc centres (m).
    pub position: &'a [[f32; 3]],
    /// Unit normals.
    pub normal: &'a [[f32; 3]],
    /// Linear RGB colours in 0..1.
    pub color: &'a [[f32; 3]],
    /// Radii (m).
    pub radius: &'a [f32],
}

/// A CPU renderer.
pub trait PluginRenderer: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the renderer from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// Fills `rgba` (arrives cleared) with `camera.width · camera.height` RGBA8 pixels, rows
    /// top to bottom.
    fn render(
        &mut self,
        splats: &SplatsRef<'_>,
        camera: &CameraC,
        lighting: &LightingC,
        rgba: &mut Vec<u8>,
    ) -> Result<(), String>;
}

/// A triangle mesh a surface reconstructor builds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SurfaceMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// One unit outward normal per vertex.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl SurfaceMesh {
    /// Empties the mesh, keeping its buffers.
    pub fn clear(&mut self) {
        self.positions.clear();
        self.normals.clear();
        self.triangles.clear();
    }
}

/// A surface reconstructor.
pub trait PluginSurface: Sized + Send + Sync + 'static {
    /// Stage name within the plugin.
    const NAME: &'static CStr;
    /// One-line description.
    const SUMMARY: &'static CStr;
    /// Builds the reconstructor from its RON params.
    fn new(params_ron: &str) -> Result<Self, String>;
    /// The surface of the points (about `spacing` apart) into `mesh` (arrives cleared).
    fn reconstruct(
        &mut self,
        positions: &[[f32; 3]],
        spacing: f32,
        mesh: &mut SurfaceMesh,
    ) -> Result<(), String>;
}
