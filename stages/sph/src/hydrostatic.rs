//! The pressure profile of a tank at rest, layer by layer, against the weight of the water
//! above each layer: what the hydrostatic tests of every pressure solver are judged by.
//!
//! Hydrostatics is p(y) A = g × (the mass above y): the reference is taken from the fluid's
//! own mass, not from a measured free-surface height. The height of the highest particle
//! (plus half a spacing), the reference before, is one particle's excursion: in the settled
//! 20-layer tank it sat 0.28 spacings above the top layer's mean, which read every layer
//! about 0.5 % of ρ0 g H low under DFSPH.

use crate::validation::layer_pressure;
use spherode_core::{Aabb, Phase, World};

/// Layer pressures and the weights above them, summed over the samples of a run.
#[derive(Debug, Clone)]
pub struct HydrostaticProfile {
    spacing: f32,
    domain: Aabb,
    g: f64,
    /// Per layer: Σ mean interior pressure, Σ mean height, Σ weight above that height per
    /// area, samples that held the layer.
    layers: Vec<LayerSums>,
    /// Σ over the samples of the whole column's weight per floor area (Pa).
    full: f64,
    samples: usize,
}

#[derive(Debug, Clone, Copy, Default)]
struct LayerSums {
    pressure: f64,
    height: f64,
    weight: f64,
    samples: usize,
}

/// One layer of a [`HydrostaticProfile`], averaged over its samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layer {
    /// Mean height of the layer's interior particles (m).
    pub y: f64,
    /// Their mean pressure (Pa).
    pub pressure: f64,
    /// g × the fluid mass above height `y` per floor area (Pa), each particle counted as a
    /// slab one spacing thick around its own height: ρ0 g (H − y) for water at rest density.
    pub hydrostatic: f64,
    /// (pressure − hydrostatic) in % of the whole column's weight per area, ρ0 g H.
    pub error_percent: f64,
}

impl HydrostaticProfile {
    /// A profile of `layers` layers of thickness `spacing` above the floor of `domain`
    /// (whose horizontal extent is the tank's floor) under gravity of magnitude `g`.
    pub fn new(layers: usize, spacing: f32, domain: Aabb, g: f32) -> HydrostaticProfile {
        HydrostaticProfile {
            spacing,
            domain,
            g: g as f64,
            layers: vec![LayerSums::default(); layers],
            full: 0.0,
            samples: 0,
        }
    }

    /// Adds the world as it is now.
    pub fn sample(&mut self, world: &World) {
        let (p, s, d) = (&world.particles, self.spacing, &self.domain);
        // Each fluid particle as a slab of its mass one spacing thick around its height: the
        // mass above a height is then continuous in it, and a layer's reference is taken at
        // the mean height of the particles measured, as ρ0 g (H − y) would be.
        let slabs: Vec<(f32, f64)> = (0..p.len())
            .filter(|&i| p.phase[i] == Phase::Fluid)
            .map(|i| (p.position[i].y, p.mass[i] as f64))
            .collect();
        let mass_above = |y: f64| -> f64 {
            slabs
                .iter()
                .map(|&(yj, m)| m * ((yj as f64 + 0.5 * s as f64 - y) / s as f64).clamp(0.0, 1.0))
                .sum()
        };
        let area = ((d.max.x - d.min.x) * (d.max.z - d.min.z)) as f64;
        let per_area = self.g / area;
        for (k, l) in self.layers.iter_mut().enumerate() {
            if let Some((pk, yk)) = layer_pressure(world, k, s, d) {
                l.pressure += pk;
                l.height += yk;
                l.weight += per_area * mass_above(yk);
                l.samples += 1;
            }
        }
        self.full += per_area * slabs.iter().map(|&(_, m)| m).sum::<f64>();
        self.samples += 1;
    }

    /// Every layer averaged over its samples (layers never held are left out).
    pub fn layers(&self) -> Vec<Layer> {
        let full = self.full / self.samples.max(1) as f64;
        self.layers
            .iter()
            .filter(|l| l.samples > 0)
            .map(|l| {
                let n = l.samples as f64;
                let (pressure, hydrostatic) = (l.pressure / n, l.weight / n);
                Layer {
                    y: l.height / n,
                    pressure,
                    hydrostatic,
                    error_percent: 100.0 * (pressure - hydrostatic) / full,
                }
            })
            .collect()
    }

    /// The largest |error| of any layer (% of ρ0 g H).
    pub fn worst_percent(&self) -> f64 {
        self.layers()
            .iter()
            .fold(0.0f64, |m, l| m.max(l.error_percent.abs()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec3, Vec3A};

    /// Two columns of four particles at exactly ρ0 g (H − y): the profile reads zero error.
    #[test]
    fn a_column_at_its_hydrostatic_pressure_reads_zero_error() {
        let (s, rho0, g) = (0.1f32, 1000.0f32, 9.81f32);
        // A 6 s × 6 s floor: the interior (two spacings in) is the middle 2 s × 2 s.
        let domain = Aabb::new(Vec3::ZERO, Vec3::new(6.0 * s, 1.0, 6.0 * s));
        let mut w = World::default();
        let layers = 4;
        let h = layers as f32 * s;
        for ix in 0..6 {
            for iz in 0..6 {
                for k in 0..layers {
                    let x = Vec3A::new(
                        (ix as f32 + 0.5) * s,
                        (k as f32 + 0.5) * s,
                        (iz as f32 + 0.5) * s,
                    );
                    w.particles
                        .push(x, Vec3A::ZERO, rho0 * s * s * s, Phase::Fluid);
                    let i = w.particles.len() - 1;
                    w.particles.pressure[i] = rho0 * g * (h - x.y);
                }
            }
        }
        let mut profile = HydrostaticProfile::new(layers, s, domain, g);
        profile.sample(&w);
        let got = profile.layers();
        assert_eq!(got.len(), layers);
        for (k, l) in got.iter().enumerate() {
            let want = (rho0 * g * (h - (k as f32 + 0.5) * s)) as f64;
            assert!((l.hydrostatic - want).abs() < 1e-3 * want, "{k}: {l:?}");
            assert!(l.error_percent.abs() < 1e-3, "{k}: {l:?}");
        }
        // A layer pushed 2 % of ρ0 g H above its weight reads +2 %.
        for i in 0..w.particles.len() {
            if w.particles.position[i].y < s {
                w.particles.pressure[i] += 0.02 * rho0 * g * h;
            }
        }
        let mut profile = HydrostaticProfile::new(layers, s, domain, g);
        profile.sample(&w);
        assert!((profile.layers()[0].error_percent - 2.0).abs() < 1e-3);
        assert!((profile.worst_percent() - 2.0).abs() < 1e-3);
    }
}
