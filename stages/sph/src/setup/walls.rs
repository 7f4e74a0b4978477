//! Where the wall particles sit and how much fluid each stands for, calibrated once on the
//! lattice so that fluid at rest against a flat wall is in equilibrium at its hydrostatic
//! pressure.

use crate::kernels::{KernelImpl, SphKernel};

/// The wall layers' offset and weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallModel {
    /// Distance (m) between the outermost fluid layer and the innermost wall layer.
    pub gap: f32,
    /// κ in ψ_b = κ ρ0 / Σ_k W_bk: how many "Akinci volumes" of fluid a wall particle stands
    /// for.
    pub weight: f32,
}

impl WallModel {
    /// The gap and weight at which fluid on the rest lattice next to a wall of `layers`
    /// planes has its interior density *and* feels the push its missing neighbours would
    /// give.
    ///
    /// The wall force here is Akinci's −ψ_b (p_i/ρ_i²) ∇W_ib: the gradient of the wall's
    /// share of the summed density, so the scheme conserves energy exactly. But a fluid
    /// neighbour j pushes with (p_i/ρ_i² + p_j/ρ_j²): with Akinci's ψ the wall gives half
    /// the push the missing fluid would, and the first layer above a floor must carry about
    /// twice its hydrostatic pressure to hold its weight (1.65 ρ g (H − y) was measured).
    /// Two conditions fix the two numbers: the summed density of the outermost fluid layer
    /// equals ρ0, and κ Σ_b ψ_b ∇W equals 2 Σ_j m_j ∇W over the missing half-space. Falls
    /// back to Akinci's own (gap one spacing, κ = 1) if no gap in [s/2, h) solves them.
    pub fn calibrate(k: &KernelImpl, s: f32, volume: f32, layers: u32) -> WallModel {
        let h = k.radius();
        let reach = (h / s).ceil() as i32 + 1;
        // Sums over one lattice plane at normal offset z: of W, and of ∂W/∂z.
        let plane = |z: f32| -> (f64, f64) {
            let (mut w, mut g) = (0.0f64, 0.0f64);
            for i in -reach..=reach {
                for j in -reach..=reach {
                    let d = glam::Vec3A::new(i as f32 * s, j as f32 * s, z);
                    let r = d.length();
                    let r2 = r * r;
                    w += k.w(r, r2) as f64;
                    g += k.grad(d, r).z as f64;
                }
            }
            (w, g)
        };
        let vol = volume as f64;
        let layers = layers.max(1) as usize;
        // Akinci's ψ/ρ0 of each wall layer: 1 / Σ W over the wall's own planes.
        let psi: Vec<f64> = (0..layers)
            .map(|a| {
                1.0 / (0..layers)
                    .map(|b| plane((a as f32 - b as f32).abs() * s).0)
                    .sum::<f64>()
            })
            .collect();
        // The outermost fluid layer (z = 0) sees fluid at z = 0, −s, −2s, … (the bulk on
        // the negative side) and the wall at z = gap + a·s.
        let fluid_density: f64 = vol * (0..=reach).map(|l| plane(-(l as f32) * s).0).sum::<f64>();
        let missing_push: f64 = 2.0 * vol * (1..=reach).map(|l| plane(l as f32 * s).1).sum::<f64>();
        let wall = |gap: f32| -> (f64, f64) {
            (0..layers).fold((0.0, 0.0), |acc, a| {
                let (w, g) = plane(gap + a as f32 * s);
                (acc.0 + psi[a] * w, acc.1 + psi[a] * g)
            })
        };
        let weight_at = |gap: f32| (1.0 - fluid_density) / wall(gap).0;
        // Residual of the force condition with κ from the density condition; the push grows
        // with the gap (W falls faster than ∇W), so bisect.
        let residual = |gap: f32| weight_at(gap) * wall(gap).1 - missing_push;
        let (mut lo, mut hi) = (0.5 * s, 0.999 * h);
        let (rl, rh) = (residual(lo), residual(hi));
        if !(rl.is_finite() && rh.is_finite()) || rl.signum() == rh.signum() {
            return WallModel {
                gap: s,
                weight: 1.0,
            };
        }
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if residual(mid).signum() == rl.signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let gap = 0.5 * (lo + hi);
        WallModel {
            gap,
            weight: weight_at(gap) as f32,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernels::{CubicSpline, FixedKernel};

    #[test]
    fn the_calibrated_wall_is_heavier_and_farther_than_akincis() {
        let s = 0.01;
        let k = KernelImpl::CubicSpline(CubicSpline::new(2.0 * s));
        for layers in [1, 2, 3] {
            let w = WallModel::calibrate(&k, s, super::super::lattice_volume(&k, s), layers);
            assert!(w.gap > s && w.gap < 2.0 * s, "{layers}: {w:?}");
            assert!(w.weight > 1.0 && w.weight < 8.0, "{layers}: {w:?}");
        }
    }
}
