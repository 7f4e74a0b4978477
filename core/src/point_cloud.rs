//! Point clouds: what samplers produce, PLY files hold and splat renderers draw.

use crate::aabb::Aabb;
use glam::Vec3;

/// Points with normals and optional colours, as arrays of equal length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PointCloud {
    /// Point positions.
    pub positions: Vec<Vec3>,
    /// Unit normals (zero where unknown).
    pub normals: Vec<Vec3>,
    /// 8-bit RGB colours, when the source had them.
    pub colors: Option<Vec<[u8; 3]>>,
}

impl PointCloud {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when the cloud has no points.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Bounds of the positions.
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.positions.iter())
    }

    /// True when every normal is non-zero (so renderers can orient splats).
    pub fn has_normals(&self) -> bool {
        !self.normals.is_empty() && self.normals.iter().all(|n| n.length_squared() > 0.0)
    }
}
