//! Clamp walls as mirrors: a fluid particle within h of a clamp face sees the mirror image
//! of every fluid neighbour across it (across two faces at an edge, three at a corner), with
//! the neighbour's mass, density and pressure and its velocity reflected (a free-slip wall).
//! The images fill the kernel support the wall cuts off, so the fluid beside a clamp face
//! has its full density instead of sinking into the face to make it up, and the image of a
//! particle pushes it off the face as the water beyond would.
//!
//! The mirrored system is symmetric (the pull of j's image on i mirrors that of i's image on
//! j), so the images conserve energy as the particles do. The images of j lie within h of i
//! only if j does (mirroring only lengthens the offset), so the neighbour lists suffice.

use glam::Vec3A;
use spherode_core::Aabb;

/// The clamp faces a particle is within reach of: per axis, the face's coordinate.
pub(crate) type Near = [Option<f32>; 3];

/// The domain's clamp faces (the top left out when it is open).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Mirrors {
    lo: Vec3A,
    hi: Vec3A,
    open_top: bool,
    /// Reach: faces farther than this from a particle mirror nothing into its support.
    reach: f32,
}

impl Mirrors {
    /// The faces of `domain` for a support radius `h`.
    pub fn new(domain: &Aabb, open_top: bool, h: f32) -> Mirrors {
        Mirrors {
            lo: domain.min.into(),
            hi: domain.max.into(),
            open_top,
            reach: h,
        }
    }

    /// The faces within h of `x` (farther faces put no image within its support), or
    /// `None` when there are none.
    #[inline]
    pub fn near(&self, x: Vec3A) -> Option<Near> {
        let mut near = [None; 3];
        let mut any = false;
        for (axis, face) in near.iter_mut().enumerate() {
            if x[axis] - self.lo[axis] < self.reach {
                *face = Some(self.lo[axis]);
                any = true;
            } else if self.hi[axis] - x[axis] < self.reach && !(self.open_top && axis == 1) {
                *face = Some(self.hi[axis]);
                any = true;
            }
        }
        any.then_some(near)
    }
}

/// Calls `f(x', v')` for every image of the particle at `x` moving at `v` across the faces
/// `near` (each face, each pair of faces, the three): positions reflected, and the velocity
/// components normal to those faces reversed.
#[inline(always)]
pub(crate) fn for_each_image(near: &Near, x: Vec3A, v: Vec3A, mut f: impl FnMut(Vec3A, Vec3A)) {
    for mask in 1u32..8 {
        let (mut xm, mut vm) = (x, v);
        let mut all = true;
        for (axis, face) in near.iter().enumerate() {
            if mask & (1 << axis) == 0 {
                continue;
            }
            match face {
                Some(c) => {
                    xm[axis] = 2.0 * c - xm[axis];
                    vm[axis] = -vm[axis];
                }
                None => all = false,
            }
        }
        if all {
            f(xm, vm);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn a_corner_particle_has_seven_images_and_an_inner_one_none() {
        let m = Mirrors::new(&Aabb::new(Vec3::ZERO, Vec3::ONE), true, 0.1);
        let x = Vec3A::new(0.01, 0.02, 0.99);
        let near = m.near(x).unwrap();
        let mut images = Vec::new();
        for_each_image(&near, x, Vec3A::ONE, |xm, vm| images.push((xm, vm)));
        assert_eq!(images.len(), 7);
        assert!(images.contains(&(Vec3A::new(-0.01, -0.02, 1.01), -Vec3A::ONE)));
        assert!(m.near(Vec3A::splat(0.5)).is_none());
        // The open top mirrors nothing.
        assert!(m.near(Vec3A::new(0.5, 0.99, 0.5)).is_none());
    }
}
