//! What the solver's unit tests build their cases from.

use super::config::Config;
use glam::Vec3A;
use rand::{Rng, SeedableRng};
use spherode_core::{Particles, Phase};

/// The solver configuration of a default pipeline (a 0.1 m fluid cube) with artificial
/// viscosity α.
pub(crate) fn default_config(alpha: f32) -> Config {
    let mut reg = spherode_core::Registry::new();
    crate::register_builtin(&mut reg);
    let mut pipeline = spherode_core::Pipeline::default();
    pipeline.scene.fluid = vec![spherode_core::pipeline::FluidBlock {
        min: glam::Vec3::ZERO,
        max: glam::Vec3::splat(0.1),
        ..Default::default()
    }];
    pipeline.sph.artificial_viscosity = alpha;
    let setup = crate::setup::SphSetup::resolve(&pipeline, &reg).unwrap();
    Config::from_setup(&setup)
}

/// `n` particles of 1 g strewn at random over a cube of side `size`: a quarter of them wall
/// particles (ψ = `psi`), an eighth sediment grains, the rest fluid.
pub(crate) fn random_cloud(n: usize, size: f32, seed: u64, psi: f32) -> Particles {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut p = Particles::default();
    for _ in 0..n {
        let x = Vec3A::new(rng.random(), rng.random(), rng.random()) * size;
        let phase = match rng.random_range(0..8) {
            0 | 1 => Phase::Boundary,
            2 => Phase::Sediment,
            _ => Phase::Fluid,
        };
        p.push(x, Vec3A::ZERO, 1e-3, phase);
        let i = p.len() - 1;
        p.psi[i] = if phase == Phase::Boundary { psi } else { 0.0 };
    }
    p
}
