//! Hand-made scenes for the erosion tests: a bed of solid particles under a layer of water,
//! brute-force neighbourhoods, and a synthetic traction (a drag that grows with the water's
//! speed plus a hydrostatic push along the normal), so the models can be tested on their own,
//! without the solver.

#![allow(dead_code)]

use spherode_core::{ErosionContext, ErosionModel, ErosionStats, Neighborhoods, World};
use spherode_core::{Particles, Phase, Vec3, Vec3A};

/// Spacing of the test scenes (m).
pub const SPACING: f32 = 0.02;
/// Support radius (m).
pub const H: f32 = 2.0 * SPACING;
/// Fluid rest density (kg/m³).
pub const RHO0: f32 = 1000.0;
/// Solid density (kg/m³).
pub const RHO_SOLID: f32 = 1600.0;

/// The context the solver would pass.
pub fn ctx() -> ErosionContext {
    ErosionContext {
        h: H,
        spacing: SPACING,
        rest_density: RHO0,
        viscosity: 0.01,
        gravity: Vec3::new(0.0, -9.81, 0.0),
    }
}

/// An `n`×`n` bed, `bed` layers deep (top at y = 0), under `water` layers of fluid moving
/// along +x at `speed`. Solid particles are fully erodible.
pub fn bed_and_water(n: usize, bed: usize, water: usize, speed: f32) -> World {
    let mut p = Particles::default();
    let s = SPACING;
    let m_solid = RHO_SOLID * s * s * s;
    let m_fluid = RHO0 * s * s * s;
    for layer in 0..bed {
        for i in 0..n {
            for k in 0..n {
                let x = Vec3A::new(i as f32 * s, -(layer as f32) * s, k as f32 * s);
                p.push(x, Vec3A::ZERO, m_solid, Phase::Solid);
                let b = p.len() - 1;
                p.sediment[b] = m_solid;
                p.psi[b] = RHO0 * s * s * s;
            }
        }
    }
    for layer in 1..=water {
        for i in 0..n {
            for k in 0..n {
                let x = Vec3A::new(i as f32 * s, layer as f32 * s, k as f32 * s);
                p.push(x, Vec3A::new(speed, 0.0, 0.0), m_fluid, Phase::Fluid);
            }
        }
    }
    World {
        particles: p,
        spacing: s,
        dt: 1e-3,
        ..Default::default()
    }
}

/// CSR neighbourhoods within `H`, self included, sorted — what the solver's search gives.
pub fn neighbors(p: &Particles, out: &mut Neighborhoods) {
    let n = p.len();
    out.reset(n);
    for i in 0..n {
        for j in 0..n {
            if (p.position[i] - p.position[j]).length_squared() < H * H {
                out.indices.push(j as u32);
            }
        }
        out.offsets[i + 1] = out.indices.len() as u32;
    }
}

/// Fills the traction of static particles as a drag of the fluid neighbours' velocity
/// (`drag` N per m/s per unit weight) plus a push of `pressure` Pa straight down.
pub fn synthetic_traction(p: &mut Particles, nbrs: &Neighborhoods, drag: f32, pressure: f32) {
    let area = SPACING * SPACING;
    for b in 0..p.len() {
        p.traction[b] = Vec3A::ZERO;
        if !matches!(p.phase[b], Phase::Solid | Phase::Boundary) {
            continue;
        }
        let mut t = Vec3A::ZERO;
        let mut touched = false;
        for &j in nbrs.of(b) {
            let j = j as usize;
            if p.phase[j] != Phase::Fluid {
                continue;
            }
            let r = (p.position[j] - p.position[b]).length() / H;
            t += p.velocity[j] * drag * (1.0 - r);
            touched = true;
        }
        if touched {
            t -= Vec3A::Y * pressure * area;
        }
        p.traction[b] = t;
    }
}

/// How the synthetic flow behaves in [`run`].
#[derive(Debug, Clone, Copy)]
pub struct Flow {
    /// Drag of the synthetic traction (N per m/s per unit weight).
    pub drag: f32,
    /// Push along −y of the synthetic traction (Pa).
    pub pressure: f32,
    /// Factor on fluid velocities each step (1: steady).
    pub decay: f32,
    /// Fluid leaving x > wrap comes back at x − wrap.
    pub wrap: f32,
}

/// Runs `steps` steps of `model`: neighbours, traction, update; fluid moves by its velocity.
pub fn run(world: &mut World, model: &dyn ErosionModel, steps: usize, flow: Flow) -> ErosionStats {
    let mut nbrs = Neighborhoods::default();
    let mut total = ErosionStats::default();
    let dt = world.dt;
    for _ in 0..steps {
        neighbors(&world.particles, &mut nbrs);
        synthetic_traction(&mut world.particles, &nbrs, flow.drag, flow.pressure);
        let s = model.update(world, &nbrs, &ctx(), dt);
        total.eroded_mass += s.eroded_mass;
        total.deposited_mass += s.deposited_mass;
        total.detached += s.detached;
        total.settled += s.settled;
        let p = &mut world.particles;
        for i in 0..p.len() {
            if p.phase[i] == Phase::Fluid {
                let mut x = p.position[i] + p.velocity[i] * dt;
                if x.x > flow.wrap {
                    x.x -= flow.wrap;
                }
                p.position[i] = x;
                p.velocity[i] *= flow.decay;
            }
        }
        world.time += dt as f64;
        world.step += 1;
    }
    total
}

/// Erodible mass spent so far: what solid particles had minus what they have, with detached
/// grains counted as fully spent.
pub fn spent(initial: &Particles, now: &Particles) -> f64 {
    (0..now.len())
        .filter(|&i| initial.phase[i] == Phase::Solid)
        .map(|i| {
            if now.phase[i] == Phase::Solid {
                (initial.sediment[i] - now.sediment[i]) as f64
            } else {
                initial.sediment[i] as f64
            }
        })
        .sum()
}

/// A channel scene for the solver: a bed of solid particles on the floor of a tank
/// (`0.4 × 0.2 × 0.08` m at spacing 0.02), under a block of water `water_height` deep over
/// the first half of the tank moving along +x at `speed` (or, still, over the whole tank),
/// with the erosion model `kind` and its RON `params`.
pub fn channel(kind: &str, params: &str, speed: f32, water_height: f32) -> spherode_core::Pipeline {
    use spherode_core::pipeline::{ErosionSettings, FluidBlock, SolidSpec, StageSpec};
    let s = SPACING;
    let mut p = spherode_core::Pipeline {
        seed: 7,
        ..Default::default()
    };
    p.scene.domain = spherode_core::Aabb::new(Vec3::ZERO, Vec3::new(0.4, 0.2, 0.08));
    p.scene.spacing = s;
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::new(0.0, 2.05 * s, 0.0),
        max: Vec3::new(
            if speed > 0.0 { 0.2 } else { 0.4 },
            2.05 * s + water_height,
            0.08,
        ),
        velocity: Vec3::new(speed, 0.0, 0.0),
        jitter: 0.1,
    }];
    p.scene.solids = vec![SolidSpec {
        mesh: "bed.obj".into(),
        ..Default::default()
    }];
    // A small, shallow tank rings under weakly compressible SPH; damping lets water at rest
    // stay at rest (speeds of a few cm/s instead of growing sloshing).
    p.sph.artificial_viscosity = 0.05;
    p.sph.xsph = 0.5;
    p.erosion = Some(ErosionSettings {
        model: StageSpec {
            kind: kind.into(),
            params: ron::from_str(params).unwrap(),
        },
        law: None,
    });
    p
}

/// Makes the bed of `p` a cohesive material with τc = `critical_stress` (Pa) eroding at
/// E = k (τ − τc) (k in kg/(m²·s·Pa)), so Partheniades' M = k τc.
pub fn material(p: &mut spherode_core::Pipeline, critical_stress: f32, k: f32) {
    let m = &mut p.scene.solids[0].material;
    m.cohesive = true;
    m.critical_stress = critical_stress;
    m.erosion_rate = k * critical_stress;
}

/// The bed of [`channel`]: two layers of solid on the floor lattice, along the whole tank.
pub fn bed_cloud() -> spherode_core::PointCloud {
    let s = SPACING;
    let mut positions = Vec::new();
    for i in 0..20 {
        for j in 0..2 {
            for k in 0..4 {
                positions.push((Vec3::new(i as f32, j as f32, k as f32) + 0.5) * s);
            }
        }
    }
    let normals = vec![Vec3::Y; positions.len()];
    spherode_core::PointCloud {
        positions,
        normals,
        colors: None,
    }
}

/// The world and solver for `p` with the bed of [`bed_cloud`].
pub fn solver_for(p: &spherode_core::Pipeline) -> (World, spherode_sph::CpuSolver) {
    let mut reg = spherode_core::Registry::new();
    spherode_sph::register_builtin(&mut reg);
    spherode_sph::cpu_start(p, &reg, &[bed_cloud()]).unwrap()
}

/// Steps until `t` simulated seconds, summing the erosion the steps report.
pub fn advance(world: &mut World, solver: &mut spherode_sph::CpuSolver, t: f64) -> (f64, f64) {
    use spherode_core::Solver;
    let (mut eroded, mut deposited) = (0.0, 0.0);
    while world.time < t {
        let s = solver.step(world).unwrap();
        eroded += s.eroded_mass;
        deposited += s.deposited_mass;
    }
    (eroded, deposited)
}
