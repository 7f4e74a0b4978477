//! What exporters and renderers receive each output frame.

use crate::particles::Particles;
use glam::Vec3;

/// A snapshot of the world at an output frame, borrowed from the solver.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Output frame number (0-based).
    pub index: usize,
    /// Simulated time in seconds.
    pub time: f64,
    /// Solver steps taken so far.
    pub steps: u64,
    /// The particles, boundary included.
    pub particles: &'a Particles,
    /// Particle spacing (m), from which splat radii follow.
    pub spacing: f32,
}

/// Oriented discs ready to draw: what every [`crate::Renderer`] consumes.
///
/// Colouring (by phase, by field) and surface selection happen before this, so a renderer is
/// only about getting discs on screen.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SplatCloud {
    /// Disc centres.
    pub positions: Vec<Vec3>,
    /// Unit disc normals.
    pub normals: Vec<Vec3>,
    /// Linear RGB colours in 0..1.
    pub colors: Vec<[f32; 3]>,
    /// Disc radii (m).
    pub radii: Vec<f32>,
}

impl SplatCloud {
    /// Number of splats.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Checks that arrays agree in length and hold finite numbers.
    pub fn validate(&self) -> crate::Result<()> {
        let n = self.positions.len();
        if self.normals.len() != n || self.colors.len() != n || self.radii.len() != n {
            return Err(crate::Error::Input("splat arrays differ in length".into()));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(crate::Error::Input(format!(
                "splat {i} has a non-finite position"
            )));
        }
        if let Some(i) = self.radii.iter().position(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(crate::Error::Input(format!("splat {i} has a bad radius")));
        }
        Ok(())
    }
}
