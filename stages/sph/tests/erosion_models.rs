//! The erosion models on hand-made scenes with a synthetic traction (no solver): thresholds,
//! rates, detachment, mass bookkeeping, settling, deposition and determinism.

mod erosion_common;

use erosion_common::*;
use spherode_core::ErosionLaw;
use spherode_core::{ErosionModel, Neighborhoods, Phase, Vec3A};
use spherode_sph::erosion::laws::{Partheniades, PartheniadesParams};
use spherode_sph::erosion::{
    SedimentTransport, SedimentTransportParams, ShearThreshold, ShearThresholdParams, StressSource,
};
use std::sync::Arc;

const N: usize = 8;
/// Drag 0.01 N per m/s, no pressure, steady flow wrapping over the bed.
const FLOW: Flow = Flow {
    drag: 0.01,
    pressure: 0.0,
    decay: 1.0,
    wrap: N as f32 * SPACING,
};

/// Partheniades with τc and k = M/τc (kg/(m²·s·Pa)): E = k (τ − τc).
fn law(critical_stress: f32, k: f32) -> Arc<dyn ErosionLaw> {
    Arc::new(
        Partheniades::new(PartheniadesParams {
            critical_stress,
            erosion_rate: k * critical_stress,
        })
        .unwrap(),
    )
}

fn shear(critical_stress: f32, k: f32) -> ShearThreshold {
    ShearThreshold::with_law(Default::default(), law(critical_stress, k)).unwrap()
}

fn shear_by_traction(critical_stress: f32, k: f32) -> ShearThreshold {
    let p = ShearThresholdParams {
        stress: StressSource::Traction,
        ..Default::default()
    };
    ShearThreshold::with_law(p, law(critical_stress, k)).unwrap()
}

fn transport(critical_stress: f32, k: f32) -> SedimentTransport {
    SedimentTransport::with_law(Default::default(), law(critical_stress, k)).unwrap()
}

/// Erodible mass spent after `steps` steps of `model` under water at `speed`.
fn spent_after(model: &dyn ErosionModel, speed: f32, steps: usize) -> f64 {
    let mut w = bed_and_water(N, 3, 3, speed);
    let before = w.particles.clone();
    run(&mut w, model, steps, Flow { decay: 1.0, ..FLOW });
    spent(&before, &w.particles)
}

#[test]
fn a_critical_stress_above_the_load_erodes_nothing() {
    // The flow's shear reaches about 40 Pa here, the drag's about 100 Pa; 1e4 Pa is far above.
    let models = [
        &shear(1e4, 100.0) as &dyn ErosionModel,
        &shear_by_traction(1e4, 100.0),
        &transport(1e4, 100.0),
    ];
    for model in models {
        let mut w = bed_and_water(N, 3, 3, 2.0);
        let before = w.particles.clone();
        let stats = run(&mut w, model, 100, FLOW);
        assert_eq!(stats.eroded_mass, 0.0, "{}", model.name());
        assert_eq!(stats.detached, 0);
        assert_eq!(
            w.particles.sediment[..N * N * 3],
            before.sediment[..N * N * 3]
        );
        assert_eq!(w.particles.mass, before.mass);
    }
}

#[test]
fn still_water_does_not_erode_whatever_its_pressure() {
    for model in [
        &shear(1e-6, 100.0) as &dyn ErosionModel,
        &transport(1e-6, 100.0),
    ] {
        let mut w = bed_and_water(N, 3, 3, 0.0);
        let before = w.particles.clone();
        let stats = run(
            &mut w,
            model,
            50,
            Flow {
                pressure: 5000.0,
                ..FLOW
            },
        );
        assert_eq!(stats.eroded_mass, 0.0, "{}", model.name());
        let p = &w.particles;
        assert!(
            p.phase == before.phase && p.mass == before.mass,
            "{}",
            model.name()
        );
        assert!(p.sediment == before.sediment, "{}", model.name());
    }
}

#[test]
fn by_traction_only_the_tangential_part_wears() {
    // A push along the bed's normal does not wear the middle of the bed; a drag along it does.
    let centre = (N / 2) * N + N / 2;
    let model = shear_by_traction(1.0, 1.0);
    let mut w = bed_and_water(N, 3, 3, 0.0);
    run(
        &mut w,
        &model,
        5,
        Flow {
            pressure: 5000.0,
            ..FLOW
        },
    );
    let budget = RHO_SOLID * SPACING.powi(3);
    assert!(w.particles.sediment[centre] > (1.0 - 1e-4) * budget);
    let slow = spent_after(&shear_by_traction(2.0, 0.05), 0.5, 60);
    let fast = spent_after(&shear_by_traction(2.0, 0.05), 1.5, 60);
    assert!(slow > 0.0 && fast > 2.0 * slow, "slow {slow}, fast {fast}");
}

#[test]
fn faster_flow_erodes_more() {
    for model in [
        &shear(2.0, 0.05) as &dyn ErosionModel,
        &transport(2.0, 0.05),
    ] {
        let slow = spent_after(model, 0.5, 60);
        let fast = spent_after(model, 1.5, 60);
        assert!(slow > 0.0, "{}: slow flow erodes too", model.name());
        assert!(
            fast > 2.0 * slow,
            "{}: slow {slow}, fast {fast}",
            model.name()
        );
    }
}

#[test]
fn a_stronger_material_erodes_less() {
    let weak = spent_after(&shear(2.0, 0.05), 1.0, 60);
    let tough = spent_after(&shear(6.0, 0.05), 1.0, 60);
    let stiff = spent_after(&shear(2.0, 0.01), 1.0, 60);
    assert!(tough < 0.6 * weak, "higher τ_c: weak {weak}, tough {tough}");
    assert!(stiff < 0.3 * weak, "lower k: weak {weak}, stiff {stiff}");
    assert!(tough > 0.0 && stiff > 0.0);
}

#[test]
fn spent_solid_detaches_as_sediment_keeping_its_mass() {
    let model = shear(2.0, 50.0);
    let mut w = bed_and_water(N, 3, 3, 1.5);
    let before = w.particles.clone();
    let stats = run(&mut w, &model, 60, FLOW);
    let p = &w.particles;
    assert!(stats.detached > 0, "{stats:?}");
    assert_eq!(p.count(Phase::Sediment), stats.detached);
    // Whole particles change phase; no mass changes hands, so the sum is exact.
    assert_eq!(p.total_mass(), before.total_mass());
    let mass: f64 = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Sediment)
        .map(|i| p.mass[i] as f64)
        .sum();
    assert!(
        (stats.eroded_mass - mass).abs() <= 1e-12 * mass,
        "{} vs {mass}",
        stats.eroded_mass
    );
    for i in 0..p.len() {
        if p.phase[i] == Phase::Sediment {
            assert_eq!(before.phase[i], Phase::Solid);
            assert_eq!(p.psi[i], 0.0);
            // Only exposed (top layer) particles erode.
            assert_eq!(p.position[i].y, 0.0);
        }
    }
}

#[test]
fn mass_is_conserved_through_erosion_and_deposition() {
    let model = SedimentTransport::with_law(
        SedimentTransportParams {
            capacity: 0.5,
            settling_speed: 0.2,
            rest_time: 0.01,
            ..Default::default()
        },
        law(2.0, 100.0),
    )
    .unwrap();
    let mut w = bed_and_water(N, 3, 4, 2.0);
    let m0 = w.particles.total_mass();
    // The flow slows to a stop, so what it picked up it must drop again.
    let stats = run(
        &mut w,
        &model,
        400,
        Flow {
            decay: 0.985,
            ..FLOW
        },
    );
    let m1 = w.particles.total_mass();
    assert!(
        stats.eroded_mass > 0.0 && stats.deposited_mass > 0.0,
        "{stats:?}"
    );
    assert!(stats.detached > 0 && stats.settled > 0, "{stats:?}");
    assert!(((m1 - m0) / m0).abs() < 1e-6, "mass {m0} → {m1}");
    let carried: f64 = (0..w.particles.len())
        .filter(|&i| w.particles.phase[i] == Phase::Fluid)
        .map(|i| w.particles.sediment[i] as f64)
        .sum();
    assert!(carried >= 0.0);
    assert!(w
        .particles
        .sediment
        .iter()
        .all(|s| s.is_finite() && *s >= 0.0));
}

#[test]
fn suspended_sediment_in_still_water_settles_onto_the_bed() {
    let model = SedimentTransport::with_law(
        SedimentTransportParams {
            settling_speed: 1.0,
            ..Default::default()
        },
        law(1e4, 1.0),
    )
    .unwrap();
    let mut w = bed_and_water(N, 2, 4, 0.0);
    let p = &mut w.particles;
    let top = p.position.iter().map(|x| x.y).fold(f32::MIN, f32::max);
    let mut load = 0.0f64;
    for i in 0..p.len() {
        if p.phase[i] == Phase::Fluid && p.position[i].y == top {
            p.sediment[i] = 1e-4;
            load += 1e-4f32 as f64;
        }
    }
    let bed_before: f64 = solid_mass(&w.particles);
    let stats = run(&mut w, &model, 300, FLOW);
    let still_carried: f64 = (0..w.particles.len())
        .filter(|&i| w.particles.phase[i] == Phase::Fluid)
        .map(|i| w.particles.sediment[i] as f64)
        .sum();
    let gained = solid_mass(&w.particles) - bed_before;
    assert!(
        still_carried < 0.01 * load,
        "{still_carried} of {load} still suspended"
    );
    assert!(
        (gained - load).abs() < 1e-3 * load,
        "bed gained {gained} of {load}"
    );
    assert!(
        (stats.deposited_mass - load).abs() < 1e-3 * load,
        "{stats:?}"
    );
}

#[test]
fn a_resting_grain_deposits_and_a_moving_one_does_not() {
    let model = SedimentTransport::with_law(
        SedimentTransportParams {
            rest_time: 0.02,
            ..Default::default()
        },
        law(1e4, 1.0),
    )
    .unwrap();
    let mut w = bed_and_water(N, 2, 0, 0.0);
    let m = RHO_SOLID * SPACING.powi(3);
    let centre = Vec3A::new(3.0 * SPACING, SPACING, 3.0 * SPACING);
    w.particles.push(centre, Vec3A::ZERO, m, Phase::Sediment);
    w.particles.push(
        centre + Vec3A::X * 2.0 * SPACING,
        Vec3A::X,
        m,
        Phase::Sediment,
    );
    let (resting, moving) = (w.particles.len() - 2, w.particles.len() - 1);
    let mut nbrs = Neighborhoods::default();
    neighbors(&w.particles, &mut nbrs);
    let mut settled = 0;
    for step in 0..30 {
        let s = model.update(&mut w, &nbrs, &ctx(), 1e-3);
        settled += s.settled;
        if step < 15 {
            assert_eq!(
                w.particles.phase[resting],
                Phase::Sediment,
                "rests {step} ms first"
            );
        }
    }
    assert_eq!(settled, 1);
    let p = &w.particles;
    assert_eq!(p.phase[resting], Phase::Solid);
    assert_eq!(
        p.sediment[resting], m,
        "a deposited grain is fully erodible"
    );
    assert!(p.psi[resting] > 0.0);
    assert_eq!(p.phase[moving], Phase::Sediment);
}

#[test]
fn the_same_scene_gives_the_same_bits_on_any_thread_count() {
    let go = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let model = transport(2.0, 20.0);
            let mut w = bed_and_water(N, 3, 3, 2.0);
            let stats = run(
                &mut w,
                &model,
                120,
                Flow {
                    decay: 0.99,
                    ..FLOW
                },
            );
            (w, stats)
        })
    };
    let (a, sa) = go(1);
    let (b, sb) = go(3);
    assert!(sa.eroded_mass > 0.0);
    assert_eq!(sa, sb);
    assert_eq!(a.particles, b.particles);
}

fn solid_mass(p: &spherode_core::Particles) -> f64 {
    (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Solid)
        .map(|i| p.mass[i] as f64)
        .sum()
}
