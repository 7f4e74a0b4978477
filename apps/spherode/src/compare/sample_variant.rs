//! A sampler variant: speed, distance of the points to the mesh, and their spacing.

use super::sim_variant::median;
use super::{CompareArgs, Measured, VariantResult};
use crate::sample_pipeline::{render_cloud, sample_job, SampleJob};
use glam::Vec3;
use rayon::prelude::*;
use spherode_core::{Mesh, Pipeline, PointCloud, Registry};
use std::collections::HashMap;
use std::time::Instant;

/// What a sampler variant measured.
#[derive(Debug, Clone)]
pub struct SampleResult {
    /// Points produced.
    pub points: usize,
    /// Median seconds per sampling run.
    pub seconds: f64,
    /// Points per second.
    pub points_per_s: f64,
    /// Mean distance of (up to 2,000) points to the mesh, over the mesh's bounding diagonal.
    pub mean_distance: f64,
    /// Largest such distance.
    pub max_distance: f64,
    /// Smallest distance between two points.
    pub min_spacing: f64,
    /// Mean nearest-neighbor distance.
    pub mean_spacing: f64,
}

/// Samples the pipeline's mesh `args.repeat` times with the variant's sampler.
pub fn measure(
    p: &Pipeline,
    reg: &Registry,
    label: &str,
    args: &CompareArgs,
) -> anyhow::Result<Option<VariantResult>> {
    let SampleJob {
        mesh,
        sampler,
        request,
    } = sample_job(p, reg)?;
    let mut times = Vec::new();
    let mut cloud = PointCloud::default();
    for _ in 0..args.repeat.max(1) {
        let t0 = Instant::now();
        cloud = sampler.sample(&mesh, &request)?.cloud;
        times.push(t0.elapsed().as_secs_f64());
    }
    let seconds = median(times.into_iter());
    let diag = mesh.bounds().size().length().max(1e-12) as f64;
    let (mean_distance, max_distance) = distance_to_mesh(&mesh, &cloud);
    let (min_spacing, mean_spacing) = spacing(&cloud);
    let image = match &p.render {
        Some(settings) => Some(render_cloud(reg, settings, &cloud)?.0),
        None => None,
    };
    Ok(Some(VariantResult {
        label: label.to_string(),
        image,
        measured: Measured::Sample(SampleResult {
            points: cloud.len(),
            seconds,
            points_per_s: cloud.len() as f64 / seconds.max(1e-12),
            mean_distance: mean_distance / diag,
            max_distance: max_distance / diag,
            min_spacing,
            mean_spacing,
        }),
    }))
}

/// Mean and largest distance from up to 2,000 evenly chosen points to the nearest triangle.
fn distance_to_mesh(mesh: &Mesh, cloud: &PointCloud) -> (f64, f64) {
    if cloud.is_empty() {
        return (0.0, 0.0);
    }
    let stride = cloud.len().div_ceil(2000).max(1);
    let d: Vec<f64> = cloud
        .positions
        .par_iter()
        .step_by(stride)
        .map(|&p| {
            (0..mesh.triangles.len())
                .map(|t| {
                    let [a, b, c] = mesh.triangle(t);
                    (closest_on_triangle(p, a, b, c) - p).length_squared()
                })
                .fold(f32::INFINITY, f32::min)
                .sqrt() as f64
        })
        .collect();
    let max = d.iter().copied().fold(0.0, f64::max);
    (d.iter().sum::<f64>() / d.len() as f64, max)
}

/// Closest point to `p` on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Smallest and mean nearest-neighbor distance, through a uniform grid.
fn spacing(cloud: &PointCloud) -> (f64, f64) {
    let n = cloud.len();
    if n < 2 {
        return (0.0, 0.0);
    }
    let b = cloud.bounds();
    let s = b.size();
    // Cells of about two points each, from the bounding box's surface area.
    let area = 2.0 * (s.x * s.y + s.y * s.z + s.z * s.x);
    let cell = (area / n as f32).sqrt().max(1e-9) * 1.5;
    let key = |p: Vec3| ((p - b.min) / cell).floor().as_ivec3();
    let mut grid: HashMap<glam::IVec3, Vec<u32>> = HashMap::new();
    for (i, &p) in cloud.positions.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i as u32);
    }
    let nearest: Vec<f32> = (0..n)
        .into_par_iter()
        .filter_map(|i| {
            let p = cloud.positions[i];
            let k = key(p);
            let mut best = f32::INFINITY;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if let Some(list) = grid.get(&(k + glam::IVec3::new(dx, dy, dz))) {
                            for &j in list {
                                if j as usize != i {
                                    best =
                                        best.min(p.distance_squared(cloud.positions[j as usize]));
                                }
                            }
                        }
                    }
                }
            }
            best.is_finite().then(|| best.sqrt())
        })
        .collect();
    if nearest.is_empty() {
        return (0.0, 0.0);
    }
    let min = nearest.iter().copied().fold(f32::INFINITY, f32::min) as f64;
    (
        min,
        nearest.iter().map(|&d| d as f64).sum::<f64>() / nearest.len() as f64,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_point_regions() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let inside = closest_on_triangle(Vec3::new(0.2, 0.2, 1.0), a, b, c);
        assert!((inside - Vec3::new(0.2, 0.2, 0.0)).length() < 1e-6);
        assert_eq!(closest_on_triangle(Vec3::new(-1.0, -1.0, 0.0), a, b, c), a);
        assert_eq!(closest_on_triangle(Vec3::new(2.0, -0.5, 0.0), a, b, c), b);
        let e = closest_on_triangle(Vec3::new(1.0, 1.0, 0.0), a, b, c);
        assert!((e - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
    }
}
