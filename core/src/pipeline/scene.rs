use super::erosion::Material;
use crate::aabb::Aabb;
use glam::Vec3;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The simulated world at t = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scene {
    /// The tank; walls are built on its faces (m).
    pub domain: Aabb,
    /// Particle spacing (m); a fluid particle's mass is ρ0 over the lattice's summed kernel,
    /// about ρ0·spacing³.
    pub spacing: f32,
    /// Boxes filled with fluid on a regular lattice.
    pub fluid: Vec<FluidBlock>,
    /// Meshes placed in the domain and filled with solid particles.
    pub solids: Vec<SolidSpec>,
    /// Seconds of damped settling before t = 0 (0: none). Fluid is placed hydrostatically
    /// compressed already; settling also lets the free surface, the corners and the fluid
    /// around solids find their discrete equilibrium, so a tank starts truly at rest (an
    /// undamped scheme keeps ringing from any start that is not).
    pub settle: f32,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            domain: Aabb::new(Vec3::ZERO, Vec3::new(1.0, 1.0, 1.0)),
            spacing: 0.02,
            fluid: Vec::new(),
            solids: Vec::new(),
            settle: 0.0,
        }
    }
}

/// A box of fluid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FluidBlock {
    /// Lower corner (m).
    pub min: Vec3,
    /// Upper corner (m).
    pub max: Vec3,
    /// Initial velocity (m/s).
    pub velocity: Vec3,
    /// Random offset of each particle, as a fraction of the spacing (breaks lattice symmetry).
    pub jitter: f32,
}

impl Default for FluidBlock {
    fn default() -> Self {
        FluidBlock {
            min: Vec3::ZERO,
            max: Vec3::splat(0.1),
            velocity: Vec3::ZERO,
            jitter: 0.0,
        }
    }
}

/// A mesh turned into a solid of particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolidSpec {
    /// Mesh file (OBJ, STL or PLY); relative to the pipeline file's folder when loaded from one.
    pub mesh: PathBuf,
    /// Uniform scale applied first; the mesh's bounding box is also centred at the origin.
    pub scale: f32,
    /// Rotation in degrees about x, then y, then z.
    pub rotation: Vec3,
    /// Where the mesh centre goes (m).
    pub translation: Vec3,
    /// Also sample the surface at the spacing, so thin parts are not lost.
    pub surface_layer: bool,
    /// What the solid is made of.
    pub material: Material,
}

impl Default for SolidSpec {
    fn default() -> Self {
        SolidSpec {
            mesh: PathBuf::new(),
            scale: 1.0,
            rotation: Vec3::ZERO,
            translation: Vec3::ZERO,
            surface_layer: false,
            material: Material::default(),
        }
    }
}
