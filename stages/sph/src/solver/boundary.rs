//! The `clamp` wall model (reflect at the domain faces with restitution), which is also the
//! backstop that keeps particles that slip through particle walls inside the box.

use rayon::prelude::*;
use spherode_core::{Aabb, Particles};

/// Reflects dynamic particles that left `domain` back in, reversing and scaling the normal
/// velocity by `restitution`. The top face is left open when `open_top`.
pub(crate) fn clamp(p: &mut Particles, domain: &Aabb, restitution: f32, open_top: bool) {
    let (lo, hi) = (domain.min, domain.max);
    let phase = &p.phase;
    (&mut p.position, &mut p.velocity)
        .into_par_iter()
        .with_min_len(1024)
        .enumerate()
        .for_each(|(i, (x, v))| {
            if !phase[i].is_dynamic() {
                return;
            }
            for axis in 0..3 {
                let (a, b) = (lo[axis], hi[axis]);
                if x[axis] < a {
                    x[axis] = (2.0 * a - x[axis]).min(b);
                    if v[axis] < 0.0 {
                        v[axis] *= -restitution;
                    }
                } else if x[axis] > b && !(open_top && axis == 1) {
                    x[axis] = (2.0 * b - x[axis]).max(a);
                    if v[axis] > 0.0 {
                        v[axis] *= -restitution;
                    }
                }
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec3, Vec3A};
    use spherode_core::Phase;

    #[test]
    fn reflects_with_restitution_and_leaves_the_top_open() {
        let mut p = Particles::default();
        p.push(
            Vec3A::new(-0.1, 0.5, 0.5),
            Vec3A::new(-2.0, 0.0, 0.0),
            1.0,
            Phase::Fluid,
        );
        p.push(
            Vec3A::new(0.5, 1.2, 0.5),
            Vec3A::new(0.0, 1.0, 0.0),
            1.0,
            Phase::Fluid,
        );
        p.push(
            Vec3A::new(-0.1, 0.5, 0.5),
            Vec3A::ZERO,
            1.0,
            Phase::Boundary,
        );
        clamp(&mut p, &Aabb::new(Vec3::ZERO, Vec3::ONE), 0.5, true);
        assert!((p.position[0].x - 0.1).abs() < 1e-6);
        assert_eq!(p.velocity[0].x, 1.0);
        assert_eq!(p.position[1].y, 1.2);
        assert_eq!(p.position[2].x, -0.1);
    }
}
