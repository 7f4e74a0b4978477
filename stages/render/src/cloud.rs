//! Point clouds (PLY files, sampler output) as splats.

use crate::normals::{estimate_normals, Grid};
use crate::shading::srgb_to_linear;
use rayon::prelude::*;
use spherode_core::pipeline::PhaseColors;
use spherode_core::{PointCloud, SplatCloud};

/// Neighbours used for PCA normals.
const PCA_NEIGHBOURS: usize = 10;
/// The neighbour whose distance sets the automatic splat radius (see [`mean_spacing`]).
const RADIUS_NEIGHBOUR: usize = 4;

/// Mean distance from each point to its 4th nearest neighbour. Used as the splat radius, it
/// closes the holes of uniformly random samples (a point is left uncovered with probability
/// about e^-4) and only thickens blue-noise samples a little.
pub fn mean_spacing(points: &[spherode_core::Vec3]) -> f32 {
    if points.len() < 2 {
        return 1.0;
    }
    let grid = Grid::new(points);
    let k = (RADIUS_NEIGHBOUR + 1).min(points.len());
    let sum: f64 = (0..points.len())
        .into_par_iter()
        .map_init(Vec::new, |nb, i| {
            grid.knn(i, k, nb);
            nb.last().map(|&(d, _)| d.sqrt() as f64).unwrap_or(0.0)
        })
        .sum();
    let mean = (sum / points.len() as f64) as f32;
    if mean > 0.0 {
        mean
    } else {
        1.0
    }
}

/// Splats for a point cloud: its own normals when it has them, else PCA normals; its own
/// colours (8-bit sRGB, converted to linear) or the default solid colour; every splat with
/// `radius`, or [`mean_spacing`] when `None`.
pub fn splats_from_cloud(cloud: &PointCloud, radius: Option<f32>) -> SplatCloud {
    let normals = if cloud.has_normals() && cloud.normals.len() == cloud.len() {
        cloud.normals.iter().map(|n| n.normalize()).collect()
    } else {
        estimate_normals(&cloud.positions, PCA_NEIGHBOURS)
    };
    let colors = match &cloud.colors {
        Some(c) if c.len() == cloud.len() => c
            .iter()
            .map(|rgb| rgb.map(|v| srgb_to_linear(v as f32 / 255.0)))
            .collect(),
        _ => vec![PhaseColors::default().solid; cloud.len()],
    };
    let r = radius.unwrap_or_else(|| mean_spacing(&cloud.positions));
    SplatCloud {
        positions: cloud.positions.clone(),
        normals,
        colors,
        radii: vec![r; cloud.len()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::Vec3;

    #[test]
    fn grid_cloud_gets_radius_from_spacing_and_estimated_normals() {
        let positions: Vec<Vec3> = (0..900)
            .map(|i| Vec3::new((i % 30) as f32, 0.0, (i / 30) as f32) * 0.05)
            .collect();
        let cloud = PointCloud {
            positions,
            normals: Vec::new(),
            colors: Some(vec![[255, 0, 0]; 900]),
        };
        let s = splats_from_cloud(&cloud, None);
        assert!(s.validate().is_ok());
        // 4th neighbour on a square lattice is at the diagonal, √2·spacing (edges a bit more).
        assert!(
            (s.radii[0] - 0.05 * 2f32.sqrt()).abs() < 0.02,
            "{}",
            s.radii[0]
        );
        assert!(s.normals.iter().all(|n| n.y.abs() > 0.999));
        assert_eq!(s.colors[0], [1.0, 0.0, 0.0]);
        assert_eq!(splats_from_cloud(&cloud, Some(0.2)).radii[5], 0.2);
    }
}
