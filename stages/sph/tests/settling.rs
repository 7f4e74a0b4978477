//! Sediment settling in still water, against Ferguson & Church (2004): detached grains (drag
//! and buoyancy through the water) and suspended sediment (carried by the water, drifting
//! down at w_s), each for two grain diameters; and grains released high reach the bed.

use spherode_core::pipeline::{ErosionSettings, FluidBlock, Material, SolidSpec, StageSpec};
use spherode_core::{Aabb, Phase, Pipeline, PointCloud, Registry, Solver, Vec3, World};
use spherode_sph::setup::GrainSettling;
use spherode_sph::CpuSolver;

const S: f32 = 0.01;
const WATER_TOP: f32 = 0.15;

/// A still tank 0.08 × 0.15 m of water over a one-layer bed of a material with grains of
/// diameter `d` and density `rho_s` that never erodes, settled for 0.3 s.
fn tank(kind: &str, params: &str, d: f32, rho_s: f32) -> Pipeline {
    let mut p = Pipeline {
        seed: 11,
        ..Default::default()
    };
    p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::new(0.08, 0.2, 0.08));
    p.scene.spacing = S;
    p.scene.settle = 0.3;
    p.sph.pressure_solver = spherode_core::pipeline::StageSpec::named("dfsph");
    p.scene.fluid = vec![FluidBlock {
        min: Vec3::ZERO,
        max: Vec3::new(0.08, WATER_TOP, 0.08),
        ..Default::default()
    }];
    p.scene.solids = vec![SolidSpec {
        mesh: "bed.obj".into(),
        material: Material {
            density: rho_s,
            grain_diameter: d,
            critical_stress: 1e6,
            erosion_rate: 1.0,
            cohesive: true,
            erodible_fraction: 1.0,
        },
        ..Default::default()
    }];
    p.erosion = Some(ErosionSettings {
        model: StageSpec {
            kind: kind.into(),
            params: ron::from_str(params).unwrap(),
        },
        law: None,
    });
    p
}

fn bed() -> PointCloud {
    let mut positions = Vec::new();
    for i in 0..8 {
        for k in 0..8 {
            positions.push(Vec3::new(i as f32 + 0.5, 0.5, k as f32 + 0.5) * S);
        }
    }
    let normals = vec![Vec3::Y; positions.len()];
    PointCloud {
        positions,
        normals,
        colors: None,
    }
}

fn start(p: &Pipeline) -> (World, CpuSolver) {
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    spherode_sph::cpu_start(p, &reg, &[bed()]).unwrap()
}

fn advance(w: &mut World, solver: &mut CpuSolver, dt: f64) {
    let end = w.time + dt;
    while w.time < end {
        solver.step(w).unwrap();
    }
}

/// Water particles of the middle of the tank between heights `lo` and `hi`, by id.
fn cloud_ids(w: &World, lo: f32, hi: f32) -> Vec<u32> {
    let p = &w.particles;
    (0..p.len())
        .filter(|&i| {
            let x = p.position[i];
            p.phase[i] == Phase::Fluid
                && x.y > lo
                && x.y < hi
                && (x.x - 0.04).abs() < 0.02
                && (x.z - 0.04).abs() < 0.02
        })
        .map(|i| p.id[i])
        .collect()
}

/// Adds a grain of the material's density beside each water particle `ids` (half a spacing
/// off its lattice site), returning the grains' ids. Grains are outside the water's sums, so
/// adding them leaves the water at rest (turning water particles into grains would leave
/// holes the water rushes into).
fn make_grains(w: &mut World, ids: &[u32], rho_s: f32) -> Vec<u32> {
    let p = &mut w.particles;
    let at: Vec<_> = (0..p.len())
        .filter(|&i| ids.contains(&p.id[i]))
        .map(|i| p.position[i] + spherode_core::Vec3A::splat(0.5 * S))
        .collect();
    let mut grains = Vec::new();
    for x in at {
        p.push(
            x,
            spherode_core::Vec3A::ZERO,
            rho_s * S * S * S,
            Phase::Sediment,
        );
        grains.push(p.id[p.len() - 1]);
    }
    grains
}

/// The mean velocity (down, m/s) of the grains `ids` relative to the water within a support
/// radius of each: the settling speed is relative to the water, and the water of a particle
/// tank is never quite still (its parasitic currents reach centimetres per second).
fn slip(w: &World, ids: &[u32]) -> f32 {
    let p = &w.particles;
    let h2 = (2.0 * S) * (2.0 * S);
    let mut sum = 0.0;
    let mut n = 0;
    for g in (0..p.len()).filter(|&i| ids.contains(&p.id[i])) {
        let (mut u, mut k) = (0.0f32, 0);
        for j in 0..p.len() {
            if p.phase[j] == Phase::Fluid && (p.position[j] - p.position[g]).length_squared() < h2 {
                u += p.velocity[j].y;
                k += 1;
            }
        }
        if k > 0 {
            sum += u / k as f32 - p.velocity[g].y;
            n += 1;
        }
    }
    sum / n.max(1) as f32
}

/// The mean sinking speed relative to the water of grains of (`d`, `rho_s`), sampled every
/// step from 0.05 s after release (past their drag relaxation) for `span`; and
/// Ferguson–Church's w_s.
fn grain_speed(d: f32, rho_s: f32, span: f64) -> (f32, f32) {
    let p = tank("shear_threshold", "()", d, rho_s);
    let (mut w, mut solver) = start(&p);
    let ids = cloud_ids(&w, 0.10, 0.13);
    assert!(ids.len() >= 8, "{} grains", ids.len());
    let ids = make_grains(&mut w, &ids, rho_s);
    advance(&mut w, &mut solver, 0.05);
    let end = w.time + span;
    let (mut sum, mut n) = (0.0f64, 0);
    while w.time < end {
        solver.step(&mut w).unwrap();
        sum += slip(&w, &ids) as f64;
        n += 1;
    }
    (
        (sum / n as f64) as f32,
        GrainSettling::resolve(&p).unwrap().settling_speed,
    )
}

#[test]
fn grains_sink_at_the_ferguson_church_speed_of_their_diameter() {
    // 3 mm and 0.5 mm quartz in water of μ = 0.01 Pa·s: w_s ≈ 0.19 and 0.019 m/s.
    for (d, span) in [(3e-3, 0.15), (0.5e-3, 0.3)] {
        let (speed, w_s) = grain_speed(d, 2650.0, span);
        eprintln!("d = {d} m: grains sink at {speed:.4} m/s, Ferguson–Church {w_s:.4} m/s");
        assert!(
            (speed / w_s - 1.0).abs() < 0.2,
            "d = {d}: {speed} m/s against {w_s} m/s"
        );
    }
}

#[test]
fn grains_released_high_in_still_water_reach_the_bed() {
    let rho_s = 2650.0;
    let p = tank("sediment_transport", "(rest_time: 0.02)", 3e-3, rho_s);
    let (mut w, mut solver) = start(&p);
    let ids = cloud_ids(&w, 0.10, 0.13);
    let ids = make_grains(&mut w, &ids, rho_s);
    let m0 = w.particles.total_mass();
    let solids0 = w.particles.count(Phase::Solid);
    advance(&mut w, &mut solver, 1.0);
    let q = &w.particles;
    // Released 0.10–0.13 m up, every grain lies on the bed: deposited (solid again), on the
    // floor's bed layer or on grains deposited before it (the bed grows a few grains high).
    let heights: Vec<f32> = (0..q.len())
        .filter(|&i| ids.contains(&q.id[i]))
        .map(|i| q.position[i].y)
        .collect();
    let highest = heights.iter().cloned().fold(f32::MIN, f32::max);
    assert!(highest < 0.05, "a grain still at {highest} m");
    let deposited = q.count(Phase::Solid) - solids0;
    assert!(
        deposited * 10 >= ids.len() * 9,
        "{deposited} of {} deposited",
        ids.len()
    );
    assert!(((q.total_mass() - m0) / m0).abs() < 1e-6);
}

/// Mass-weighted mean height of the sediment the water carries.
fn suspended_height(w: &World) -> (f32, f64) {
    let p = &w.particles;
    let (mut my, mut m) = (0.0f64, 0.0f64);
    for i in 0..p.len() {
        if p.phase[i] == Phase::Fluid && p.sediment[i] > 0.0 {
            my += p.sediment[i] as f64 * p.position[i].y as f64;
            m += p.sediment[i] as f64;
        }
    }
    ((my / m) as f32, m)
}

#[test]
fn a_suspended_cloud_settles_at_the_ferguson_church_speed() {
    // 1 mm and 0.3 mm quartz in water of μ = 0.01 Pa·s: w_s ≈ 4.4 and 0.75 cm/s.
    for d in [1e-3, 0.3e-3] {
        // No capacity: still water holds nothing up.
        let p = tank("sediment_transport", "(capacity: 0.0)", d, 2650.0);
        let (mut w, mut solver) = start(&p);
        let ids = cloud_ids(&w, 0.09, 0.13);
        let load = 1e-6f32;
        for i in 0..w.particles.len() {
            if ids.contains(&w.particles.id[i]) {
                w.particles.sediment[i] = load;
            }
        }
        let m0 = w.particles.total_mass();
        let w_s = spherode_sph::erosion::settling_speed(&p, &p.scene.solids[0].material);
        let span = (0.03 / w_s as f64).min(0.6);
        let (y0, _) = suspended_height(&w);
        let t0 = w.time;
        // The sediment's centre moves with the water that carries it plus its drift; the
        // water's own motion (parasitic currents) is taken out step by step.
        let mut carried_by_water = 0.0f64;
        let mut before = vec![(0.0f32, 0.0f32); w.particles.len()];
        while w.time < t0 + span {
            let q = &w.particles;
            for i in 0..q.len() {
                before[q.id[i] as usize] = (q.position[i].y, q.sediment[i]);
            }
            solver.step(&mut w).unwrap();
            let q = &w.particles;
            let (mut my, mut m) = (0.0f64, 0.0f64);
            for i in 0..q.len() {
                let (y, load) = before[q.id[i] as usize];
                if q.phase[i] == Phase::Fluid && load > 0.0 {
                    my += load as f64 * (q.position[i].y - y) as f64;
                    m += load as f64;
                }
            }
            carried_by_water += my / m;
        }
        let (y1, carried) = suspended_height(&w);
        let drift = y1 as f64 - y0 as f64 - carried_by_water;
        let speed = (-drift / (w.time - t0)) as f32;
        eprintln!("d = {d} m: the cloud sinks at {speed:.4} m/s, Ferguson–Church {w_s:.4} m/s");
        assert!(
            carried > 0.5 * (load * ids.len() as f32) as f64,
            "the cloud reached the bed"
        );
        assert!(
            (speed / w_s - 1.0).abs() < 0.1,
            "d = {d}: {speed} m/s against {w_s} m/s"
        );
        assert!(((w.particles.total_mass() - m0) / m0).abs() < 1e-6);
    }
}
