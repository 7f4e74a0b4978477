//! The volume a particle stands for on the rest lattice.

use crate::kernels::{KernelImpl, SphKernel};

/// 1 / Σ_j W(x_i − x_j) over a simple cubic lattice of `spacing`, self included (m³).
///
/// Summation density gives ρ = m Σ W, and on a lattice Σ W is not exactly 1/s³ (poly6's sum
/// is 1.0098/s³ at h = 2s): with m = ρ0 s³ every scene would start about 1 % compressed and
/// its first motion would be the release of that pressure. With m = ρ0 · this volume, the
/// lattice sums to ρ0 exactly.
pub fn lattice_volume(kernel: &KernelImpl, spacing: f32) -> f32 {
    let reach = (kernel.radius() / spacing).ceil() as i32 + 1;
    let mut sum = 0.0f64;
    for i in -reach..=reach {
        for j in -reach..=reach {
            for k in -reach..=reach {
                let d = glam::Vec3::new(i as f32, j as f32, k as f32) * spacing;
                let r2 = d.length_squared();
                sum += kernel.w(r2.sqrt(), r2) as f64;
            }
        }
    }
    (1.0 / sum) as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{CubicSpline, FixedKernel, Poly6};

    #[test]
    fn close_to_the_cube_of_the_spacing() {
        let s = 0.01;
        for k in [
            KernelImpl::Poly6(Poly6::new(2.0 * s)),
            KernelImpl::CubicSpline(CubicSpline::new(2.0 * s)),
        ] {
            let v = lattice_volume(&k, s);
            assert!((v / (s * s * s) - 1.0).abs() < 0.03, "{v}");
        }
        let poly6 = lattice_volume(&KernelImpl::Poly6(Poly6::new(2.0 * s)), s);
        assert!(
            (s * s * s / poly6 - 1.0098).abs() < 1e-3,
            "{}",
            s * s * s / poly6
        );
    }
}
