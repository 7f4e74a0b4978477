//! A bounding-volume hierarchy over triangles for inside tests and nearest-surface queries.
//!
//! Each node also stores the data of the fast winding-number approximation (Barill et al.
//! 2018): the area-weighted centroid, the summed area vector and a bounding radius. A query
//! point far from a node (distance > β · radius) sees that node's triangles as one dipole, so
//! an inside test costs O(log T) instead of O(T).

use glam::Vec3;
use std::f32::consts::PI;

const LEAF_SIZE: usize = 8;

#[derive(Debug, Clone, Copy)]
struct Node {
    min: Vec3,
    max: Vec3,
    /// Area-weighted centroid of the node's triangles.
    center: Vec3,
    /// Σ area · unit normal over the node's triangles.
    area_normal: Vec3,
    /// Distance from `center` within which every triangle of the node lies.
    radius: f32,
    /// Leaf: first triangle; inner: index of the left child (the right one follows it).
    first: u32,
    /// Triangles in a leaf; 0 for an inner node.
    count: u32,
}

/// The result of a nearest-surface query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nearest {
    /// Closest point on the surface.
    pub point: Vec3,
    /// Distance to it.
    pub distance: f32,
    /// Triangle it lies on (index into the mesh's triangles).
    pub triangle: u32,
    /// Barycentric coordinates of the point on that triangle.
    pub barycentric: Vec3,
}

/// A BVH over a triangle soup.
#[derive(Debug, Clone)]
pub struct TriangleBvh {
    nodes: Vec<Node>,
    /// Triangle corners in BVH order.
    tris: Vec<[Vec3; 3]>,
    /// Original triangle index of each entry of `tris`.
    ids: Vec<u32>,
}

impl TriangleBvh {
    /// Builds the hierarchy by median splits on the longest axis of the centroid bounds.
    pub fn new(triangles: &[[Vec3; 3]]) -> Self {
        let mut ids: Vec<u32> = (0..triangles.len() as u32).collect();
        let centroids: Vec<Vec3> = triangles
            .iter()
            .map(|t| (t[0] + t[1] + t[2]) / 3.0)
            .collect();
        let mut nodes = Vec::with_capacity(2 * triangles.len() / LEAF_SIZE + 1);
        nodes.push(placeholder());
        if !triangles.is_empty() {
            build(&mut nodes, 0, &mut ids, 0, triangles, &centroids);
        }
        let tris = ids.iter().map(|&i| triangles[i as usize]).collect();
        TriangleBvh { nodes, tris, ids }
    }

    /// Generalized winding number of the surface at `q`: ≈ 1 inside a closed, outward-wound
    /// surface, ≈ 0 outside (−1 inside an inside-out one), fractional near holes. `beta`
    /// trades accuracy for speed (2 is Barill et al.'s choice).
    pub fn winding_number(&self, q: Vec3, beta: f32) -> f32 {
        if self.tris.is_empty() {
            return 0.0;
        }
        let mut sum = 0.0f32;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            let d = node.center - q;
            let dist2 = d.length_squared();
            if dist2 > (beta * node.radius).powi(2) {
                // Far field: the node's triangles act as one dipole of strength area_normal.
                sum += d.dot(node.area_normal) / (dist2 * dist2.sqrt());
            } else if node.count > 0 {
                let lo = node.first as usize;
                for t in &self.tris[lo..lo + node.count as usize] {
                    sum += solid_angle(t, q);
                }
            } else {
                stack[top] = node.first;
                stack[top + 1] = node.first + 1;
                top += 2;
            }
        }
        sum / (4.0 * PI)
    }

    /// The closest surface point to `q`.
    pub fn nearest(&self, q: Vec3) -> Option<Nearest> {
        if self.tris.is_empty() {
            return None;
        }
        let mut best = (f32::INFINITY, 0usize, Vec3::ZERO, Vec3::ZERO);
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if box_distance2(node.min, node.max, q) >= best.0 {
                continue;
            }
            if node.count > 0 {
                let lo = node.first as usize;
                for (k, t) in self.tris[lo..lo + node.count as usize].iter().enumerate() {
                    let (p, bary) = closest_on_triangle(q, t);
                    let d2 = p.distance_squared(q);
                    if d2 < best.0 {
                        best = (d2, lo + k, p, bary);
                    }
                }
            } else {
                let (l, r) = (node.first, node.first + 1);
                let dl = box_distance2(self.nodes[l as usize].min, self.nodes[l as usize].max, q);
                let dr = box_distance2(self.nodes[r as usize].min, self.nodes[r as usize].max, q);
                // Push the farther child first so the nearer one is searched first.
                let (far, near) = if dl < dr { (r, l) } else { (l, r) };
                stack[top] = far;
                stack[top + 1] = near;
                top += 2;
            }
        }
        Some(Nearest {
            point: best.2,
            distance: best.0.sqrt(),
            triangle: self.ids[best.1],
            barycentric: best.3,
        })
    }
}

fn placeholder() -> Node {
    Node {
        min: Vec3::ZERO,
        max: Vec3::ZERO,
        center: Vec3::ZERO,
        area_normal: Vec3::ZERO,
        radius: 0.0,
        first: 0,
        count: 0,
    }
}

/// Fills node `at` for triangles `ids` (which start at `offset` in the final order).
fn build(
    nodes: &mut Vec<Node>,
    at: usize,
    ids: &mut [u32],
    offset: usize,
    tris: &[[Vec3; 3]],
    centroids: &[Vec3],
) {
    let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let (mut cmin, mut cmax) = (min, max);
    let mut area_sum = 0.0f32;
    let mut weighted = Vec3::ZERO;
    let mut area_normal = Vec3::ZERO;
    for &i in ids.iter() {
        let t = &tris[i as usize];
        for p in t {
            min = min.min(*p);
            max = max.max(*p);
        }
        let c = centroids[i as usize];
        cmin = cmin.min(c);
        cmax = cmax.max(c);
        let an = 0.5 * (t[1] - t[0]).cross(t[2] - t[0]);
        let a = an.length();
        area_sum += a;
        weighted += a * c;
        area_normal += an;
    }
    let center = if area_sum > 0.0 {
        weighted / area_sum
    } else {
        0.5 * (min + max)
    };
    let radius = ids
        .iter()
        .flat_map(|&i| tris[i as usize])
        .map(|p| p.distance(center))
        .fold(0.0f32, f32::max);
    nodes[at] = Node {
        min,
        max,
        center,
        area_normal,
        radius,
        first: offset as u32,
        count: 0,
    };
    if ids.len() <= LEAF_SIZE {
        nodes[at].count = ids.len() as u32;
        return;
    }
    let axis = (cmax - cmin).max_position();
    let mid = ids.len() / 2;
    ids.select_nth_unstable_by(mid, |&a, &b| {
        centroids[a as usize][axis]
            .total_cmp(&centroids[b as usize][axis])
            .then(a.cmp(&b))
    });
    let left = nodes.len();
    nodes.push(placeholder());
    nodes.push(placeholder());
    nodes[at].first = left as u32;
    let (lo, hi) = ids.split_at_mut(mid);
    build(nodes, left, lo, offset, tris, centroids);
    build(nodes, left + 1, hi, offset + mid, tris, centroids);
}

/// Signed solid angle of triangle `t` seen from `q` (Van Oosterom & Strackee 1983);
/// positive when `q` is behind the counter-clockwise front face.
#[inline]
pub fn solid_angle(t: &[Vec3; 3], q: Vec3) -> f32 {
    let (a, b, c) = (t[0] - q, t[1] - q, t[2] - q);
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let num = a.dot(b.cross(c));
    let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    2.0 * num.atan2(den)
}

fn box_distance2(min: Vec3, max: Vec3, q: Vec3) -> f32 {
    let d = (min - q).max(q - max).max(Vec3::ZERO);
    d.length_squared()
}

/// Closest point on a triangle and its barycentric coordinates (Ericson, Real-Time Collision
/// Detection, 5.1.5).
pub fn closest_on_triangle(p: Vec3, t: &[Vec3; 3]) -> (Vec3, Vec3) {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Vec3::X);
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Vec3::Y);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + v * ab, Vec3::new(1.0 - v, v, 0.0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Vec3::Z);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + w * ac, Vec3::new(1.0 - w, 0.0, w));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + w * (c - b), Vec3::new(0.0, 1.0 - w, w));
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (a + ab * v + ac * w, Vec3::new(1.0 - v - w, v, w))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube() -> Vec<[Vec3; 3]> {
        crate::shapes::cube_mesh(1.0)
            .triangles
            .iter()
            .map(|t| t.map(|i| crate::shapes::cube_mesh(1.0).positions[i as usize]))
            .collect()
    }

    #[test]
    fn winding_number_is_one_inside_and_zero_outside() {
        let bvh = TriangleBvh::new(&cube());
        assert!((bvh.winding_number(Vec3::splat(0.1), 2.0) - 1.0).abs() < 1e-3);
        assert!(bvh.winding_number(Vec3::new(3.0, 0.2, 0.1), 2.0).abs() < 1e-3);
    }

    #[test]
    fn nearest_point_on_a_cube_face() {
        let bvh = TriangleBvh::new(&cube());
        let n = bvh.nearest(Vec3::new(0.1, 0.45, 0.0)).unwrap();
        assert!((n.point - Vec3::new(0.1, 0.5, 0.0)).length() < 1e-5);
        assert!((n.distance - 0.05).abs() < 1e-5);
    }
}
