//! How deep below its surface each particle of a sampled solid lies: the field that shows,
//! once erosion has exposed a particle, how far the bed has worn there.

use glam::Vec3;
use std::collections::HashMap;

/// For each point of one solid's cloud (spacing `s`), its distance to the nearest surface
/// point (0 on the surface). A surface point is one with fewer than three quarters of the
/// neighbours within 1.5 s that the fullest points of the cloud have: a point with water or
/// air on one side lacks about half of them. Set-up only: a grid of cells of 1.5 s.
pub fn depth_below_surface(points: &[Vec3], s: f32) -> Vec<f32> {
    let n = points.len();
    if n == 0 || s.is_nan() || s <= 0.0 {
        return vec![0.0; n];
    }
    let r = 1.5 * s;
    let cell = |x: Vec3| {
        let c = (x / r).floor();
        (c.x as i32, c.y as i32, c.z as i32)
    };
    let mut grid: HashMap<(i32, i32, i32), Vec<usize>> = HashMap::new();
    for (i, &x) in points.iter().enumerate() {
        grid.entry(cell(x)).or_default().push(i);
    }
    let count: Vec<usize> = points
        .iter()
        .map(|&x| {
            let (cx, cy, cz) = cell(x);
            let mut c = 0;
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if let Some(list) = grid.get(&(cx + dx, cy + dy, cz + dz)) {
                            c += list
                                .iter()
                                .filter(|&&j| (points[j] - x).length_squared() < r * r)
                                .count();
                        }
                    }
                }
            }
            c
        })
        .collect();
    let full = count.iter().copied().max().unwrap_or(0);
    let surface: Vec<Vec3> = (0..n)
        .filter(|&i| 4 * count[i] < 3 * full)
        .map(|i| points[i])
        .collect();
    if surface.is_empty() {
        return vec![0.0; n];
    }
    points
        .iter()
        .map(|&x| {
            surface
                .iter()
                .map(|&y| (x - y).length_squared())
                .fold(f32::INFINITY, f32::min)
                .sqrt()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_is_shallow_at_its_faces_and_deep_at_its_centre() {
        let s = 0.1;
        let mut pts = Vec::new();
        for i in 0..9 {
            for j in 0..9 {
                for k in 0..9 {
                    pts.push(Vec3::new(i as f32, j as f32, k as f32) * s);
                }
            }
        }
        let d = depth_below_surface(&pts, s);
        let at = |i: usize, j: usize, k: usize| d[(i * 9 + j) * 9 + k];
        assert_eq!(at(0, 4, 4), 0.0);
        assert!((at(1, 4, 4) - s).abs() < 1e-5, "{}", at(1, 4, 4));
        assert!((at(4, 4, 4) - 4.0 * s).abs() < 1e-5, "{}", at(4, 4, 4));
    }
}
