//! Measurements the validation scenes are judged by (dam-break front, hydrostatic
//! pressure), shared by the tests, the benches and the app.

use spherode_core::{Phase, World};

/// The dam-break surge front: the largest x of any fluid particle (m).
pub fn front_position(world: &World) -> f32 {
    let p = &world.particles;
    (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .map(|i| p.position[i].x)
        .fold(f32::NEG_INFINITY, f32::max)
}

/// The highest fluid particle (m): the free-surface height of a tank at rest.
pub fn surface_height(world: &World) -> f32 {
    let p = &world.particles;
    (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .map(|i| p.position[i].y)
        .fold(f32::NEG_INFINITY, f32::max)
}

/// Mean pressure of the fluid particles whose height lies in [y0, y1) (Pa); `None` if none.
pub fn mean_pressure_in_band(world: &World, y0: f32, y1: f32) -> Option<f32> {
    let p = &world.particles;
    let (mut s, mut n) = (0.0f64, 0usize);
    for i in 0..p.len() {
        if p.phase[i] == Phase::Fluid && p.position[i].y >= y0 && p.position[i].y < y1 {
            s += p.pressure[i] as f64;
            n += 1;
        }
    }
    (n > 0).then(|| (s / n as f64) as f32)
}

/// Total momentum Σ m v of the dynamic particles (kg·m/s), in f64.
pub fn momentum(world: &World) -> [f64; 3] {
    let p = &world.particles;
    let mut m = [0.0f64; 3];
    for i in 0..p.len() {
        if p.phase[i].is_dynamic() {
            for (a, out) in m.iter_mut().enumerate() {
                *out += p.mass[i] as f64 * p.velocity[i][a] as f64;
            }
        }
    }
    m
}

/// Potential energy −Σ m g·x of the dynamic particles (J), in f64: with the kinetic energy,
/// the figure a scheme that conserves energy keeps (and viscosity only lowers).
pub fn potential_energy(p: &spherode_core::Particles, gravity: glam::Vec3) -> f64 {
    let g = gravity.as_dvec3();
    (0..p.len())
        .filter(|&i| p.phase[i].is_dynamic())
        .map(|i| -(p.mass[i] as f64) * g.dot(p.position[i].as_dvec3()))
        .sum()
}

/// Kinetic plus potential energy of the dynamic particles (J).
pub fn mechanical_energy(world: &World, gravity: glam::Vec3) -> f64 {
    world.particles.kinetic_energy() + potential_energy(&world.particles, gravity)
}

/// The mean pressure (Pa) and height (m) of the fluid layer `k` of a tank at rest (the
/// particles whose height above the floor `domain.min.y` lies in [k s, (k + 1) s)), away
/// from the side walls (two spacings in from each); `None` if it holds none. What the
/// hydrostatic tests hold against ρ0 g (H − y), layer by layer, the first above the floor
/// included.
pub fn layer_pressure(
    world: &World,
    k: usize,
    spacing: f32,
    domain: &spherode_core::Aabb,
) -> Option<(f64, f64)> {
    let (p, s, lo, hi) = (&world.particles, spacing, domain.min, domain.max);
    let (mut sp, mut sy, mut n) = (0.0f64, 0.0f64, 0usize);
    for i in 0..p.len() {
        let x = p.position[i];
        let inside = x.x > lo.x + 2.0 * s
            && x.x < hi.x - 2.0 * s
            && x.z > lo.z + 2.0 * s
            && x.z < hi.z - 2.0 * s;
        let band = ((x.y - lo.y) / s).floor() as i64 == k as i64;
        if p.phase[i] == Phase::Fluid && inside && band {
            sp += p.pressure[i] as f64;
            sy += x.y as f64;
            n += 1;
        }
    }
    (n > 0).then(|| (sp / n as f64, sy / n as f64))
}
