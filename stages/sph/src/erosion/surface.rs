//! What the fluid does to one solid particle: is it exposed, which way does its surface face,
//! and how much tangential (shear) stress does the flow put on it.
//!
//! Plain functions on the particle arrays, inlined into the models' rayon loops: no trait
//! objects, nothing allocated.

use super::params::StressSource;
use glam::Vec3A;
use spherode_core::{Particles, Phase};

/// Smoothing weight (1 − r²/h²)³, the poly6 shape without its normalization; used where only
/// ratios of weights matter (sharing mass among neighbours).
#[inline]
pub(crate) fn weight(r2: f32, h2: f32) -> f32 {
    let x = 1.0 - r2 / h2;
    if x > 0.0 {
        x * x * x
    } else {
        0.0
    }
}

/// The normalized poly6 kernel W(r, h) = 315/(64π h⁹)(h² − r²)³, the density kernel the
/// Akinci volume weight ψ = ρ0 / Σ_k W is defined with.
#[inline]
pub(crate) fn poly6(r2: f32, h: f32) -> f32 {
    let h2 = h * h;
    if r2 >= h2 {
        return 0.0;
    }
    let d = h2 - r2;
    315.0 / (64.0 * std::f32::consts::PI * h2 * h2 * h2 * h2 * h) * d * d * d
}

/// True for particles that do not move and hold the fluid back (erodible solid and walls).
#[inline]
pub(crate) fn is_static(p: Phase) -> bool {
    matches!(p, Phase::Solid | Phase::Boundary)
}

/// How the flow loads an exposed solid particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Load {
    /// Shear stress on the surface (Pa).
    pub shear: f32,
    /// Σ weight over the fluid neighbours; what suspended mass is shared out by.
    pub fluid_weight: f32,
}

/// What [`load_on`] needs besides the particles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LoadSetup {
    /// Which measure of shear.
    pub stress: StressSource,
    /// Support radius h (m).
    pub h: f32,
    /// Particle spacing (m); the particle's share of the surface is spacing².
    pub spacing: f32,
    /// Fluid dynamic viscosity μ (Pa·s).
    pub viscosity: f32,
    /// ρ0·C_f of the quadratic friction law (kg/m³).
    pub turbulent: f32,
}

/// The load on solid particle `b`, or `None` when no fluid particle touches it (interior
/// particles, or ones buried under sediment, do not erode).
///
/// The surface normal n is the direction away from the other static particles (the negative
/// gradient of the solid's colour field, with the spiky kernel's shape). Where that is
/// degenerate (a lone particle, a thin sliver) the direction toward the fluid stands in.
///
/// - [`StressSource::Velocity`]: the wall shear stress of the near-wall flow: with ū the
///   kernel-weighted mean velocity of the fluid neighbours relative to the wall, ū_t its part
///   along the surface and d̄ their mean distance from it along n (at least half a spacing),
///   τ = max(μ|ū_t|/d̄, ρ0·C_f·|ū_t|²): the laminar law (exact for a linear profile, as in
///   Couette flow) until the near-wall Reynolds number ρ0 ū d̄/μ passes 1/C_f, then the
///   turbulent, quadratic friction law. Zero in still water, whatever the pressure.
/// - [`StressSource::Traction`]: the part of the traction the solver accumulated that lies
///   along the surface, per particle area spacing². It also sees the pressure drag on faces
///   that meet the flow, and the buoyancy of wall particles (≈ ρ0·g·spacing/2 on vertical
///   faces) even in still water.
#[inline]
pub(crate) fn load_on(p: &Particles, nbrs: &[u32], b: usize, s: &LoadSetup) -> Option<Load> {
    let h = s.h;
    let h2 = h * h;
    let xb = p.position[b];
    let vb = p.velocity[b];
    let mut solid_dir = Vec3A::ZERO;
    let mut solid_mag = 0.0f32;
    let mut fluid_dir = Vec3A::ZERO;
    let mut fluid_mag = 0.0f32;
    let mut fluid_weight = 0.0f32;
    let mut mean_offset = Vec3A::ZERO;
    let mut mean_velocity = Vec3A::ZERO;
    for &k in nbrs {
        let k = k as usize;
        if k == b {
            continue;
        }
        let d = xb - p.position[k];
        let r2 = d.length_squared();
        if r2 >= h2 || r2 <= 0.0 {
            continue;
        }
        let r = r2.sqrt();
        let q = 1.0 - r / h;
        let g = q * q;
        match p.phase[k] {
            Phase::Fluid => {
                let w = weight(r2, h2);
                fluid_dir -= d * (g / r);
                fluid_mag += g;
                fluid_weight += w;
                mean_offset -= d * w;
                mean_velocity += (p.velocity[k] - vb) * w;
            }
            Phase::Solid | Phase::Boundary => {
                solid_dir += d * (g / r);
                solid_mag += g;
            }
            Phase::Sediment => {}
        }
    }
    if fluid_weight <= 0.0 {
        return None;
    }
    let normal = if solid_dir.length() > 0.1 * solid_mag {
        solid_dir.normalize()
    } else if fluid_dir.length() > 0.1 * fluid_mag {
        fluid_dir.normalize()
    } else {
        Vec3A::ZERO
    };
    let tangential = |v: Vec3A| v - normal * v.dot(normal);
    let shear = match s.stress {
        StressSource::Velocity => {
            let slip = tangential(mean_velocity / fluid_weight).length();
            let gap = (mean_offset.dot(normal) / fluid_weight).max(0.5 * s.spacing);
            // The laminar law in a viscous sublayer, the quadratic one once the near-wall
            // Reynolds number ρ ū d̄/μ passes 1/C_f: whichever stress is larger.
            (s.viscosity * slip / gap).max(s.turbulent * slip * slip)
        }
        StressSource::Traction => tangential(p.traction[b]).length() / (s.spacing * s.spacing),
    };
    Some(Load {
        shear,
        fluid_weight,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3×3 sheet of solid at y = 0 with one fluid particle above the centre.
    fn sheet() -> (Particles, Vec<u32>) {
        let mut p = Particles::default();
        for i in 0..3 {
            for k in 0..3 {
                let x = Vec3A::new(i as f32 - 1.0, 0.0, k as f32 - 1.0) * 0.1;
                p.push(x, Vec3A::ZERO, 1.0, Phase::Solid);
            }
        }
        for i in 0..3 {
            for k in 0..3 {
                let x = Vec3A::new(i as f32 - 1.0, -1.0, k as f32 - 1.0) * 0.1;
                p.push(x, Vec3A::ZERO, 1.0, Phase::Solid);
            }
        }
        p.push(Vec3A::new(0.0, 0.1, 0.0), Vec3A::ZERO, 1.0, Phase::Fluid);
        let all = (0..p.len() as u32).collect();
        (p, all)
    }

    #[test]
    fn shear_is_the_tangential_part_of_the_traction() {
        let (mut p, all) = sheet();
        let centre = 4;
        p.traction[centre] = Vec3A::new(3.0, -4.0, 0.0);
        let setup = LoadSetup {
            stress: StressSource::Traction,
            ..setup(0.25)
        };
        let load = load_on(&p, &all, centre, &setup).unwrap();
        // The normal of the top sheet's centre points up, so only x counts: 3 N / 0.01 m².
        assert!((load.shear - 300.0).abs() < 1e-2, "{load:?}");
        assert!(load.fluid_weight > 0.0);
    }

    #[test]
    fn a_particle_without_fluid_around_it_is_not_loaded() {
        let (mut p, all) = sheet();
        let bottom = 13;
        p.traction[bottom] = Vec3A::X;
        assert_eq!(load_on(&p, &all, bottom, &setup(0.12)), None);
    }

    fn setup(h: f32) -> LoadSetup {
        LoadSetup {
            stress: StressSource::Velocity,
            h,
            spacing: 0.1,
            viscosity: 0.5,
            turbulent: 2.0,
        }
    }

    #[test]
    fn wall_shear_follows_the_laminar_and_quadratic_laws() {
        let (mut p, all) = sheet();
        let fluid = p.len() - 1;
        let centre = 4;
        p.traction[centre] = Vec3A::new(0.0, -100.0, 0.0);
        let still = load_on(&p, &all, centre, &setup(0.25)).unwrap();
        assert_eq!(still.shear, 0.0, "no flow, no shear, whatever the pressure");
        p.velocity[fluid] = Vec3A::new(3.0, -1.0, 4.0);
        let load = load_on(&p, &all, centre, &setup(0.25)).unwrap();
        // One fluid neighbour 0.1 m above: slip 5 m/s over a gap of 0.1 m; the laminar
        // stress (25 Pa) is below the quadratic one (50 Pa).
        let want = f32::max(0.5 * 5.0 / 0.1, 2.0 * 25.0);
        assert!(
            (load.shear - want).abs() < 1e-3 * want,
            "{} vs {want}",
            load.shear
        );
    }

    #[test]
    fn poly6_integrates_to_one() {
        let h = 1.0f32;
        let n = 40;
        let dx = 2.0 * h / n as f32;
        let mut sum = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let c = |a: usize| -h + (a as f32 + 0.5) * dx;
                    let r2 = c(i) * c(i) + c(j) * c(j) + c(k) * c(k);
                    sum += poly6(r2, h) as f64 * (dx * dx * dx) as f64;
                }
            }
        }
        assert!((sum - 1.0).abs() < 1e-2, "{sum}");
    }
}
