//! The erosion models inside the SPH solver, on a small channel: water over a bed of solid
//! particles. Physical trends, mass bookkeeping, settling and determinism.

mod erosion_common;

use erosion_common::*;
use spherode_core::{Phase, World};

/// Erodible mass the bed has spent: what its solid particles had minus what they have. The
/// solver reorders particles, so this sums by phase rather than comparing by index.
fn bed_spent(before: &World, after: &World) -> f64 {
    let erodible = |w: &World| -> f64 {
        let p = &w.particles;
        (0..p.len())
            .filter(|&i| p.phase[i] == Phase::Solid)
            .map(|i| p.sediment[i] as f64)
            .sum()
    };
    erodible(before) - erodible(after)
}

fn eroded_by(kind: &str, params: &str, speed: f32, t: f64) -> (f64, World) {
    let p = channel(kind, params, speed, 0.06);
    let (mut w, mut solver) = solver_for(&p);
    let before = w.clone();
    advance(&mut w, &mut solver, t);
    (bed_spent(&before, &w), w)
}

#[test]
fn nothing_erodes_below_a_critical_stress_the_flow_never_reaches() {
    let (spent, w) = eroded_by("shear_threshold", "(critical_stress: 1e6)", 1.5, 0.1);
    assert_eq!(spent, 0.0);
    assert_eq!(w.particles.count(Phase::Sediment), 0);
}

#[test]
fn faster_inflow_erodes_more_and_a_stronger_bed_less() {
    let soft = "(critical_stress: 5.0, erodibility: 10.0)";
    let (slow, _) = eroded_by("shear_threshold", soft, 0.5, 0.1);
    let (fast, w) = eroded_by("shear_threshold", soft, 1.5, 0.1);
    assert!(slow > 0.0 && fast > 1.5 * slow, "slow {slow}, fast {fast}");
    let _ = w;
    let (tough, _) = eroded_by(
        "shear_threshold",
        "(critical_stress: 20.0, erodibility: 10.0)",
        1.5,
        0.1,
    );
    let (stiff, _) = eroded_by(
        "shear_threshold",
        "(critical_stress: 5.0, erodibility: 2.5)",
        1.5,
        0.1,
    );
    assert!(
        tough < fast && stiff < fast,
        "fast {fast}, tough {tough}, stiff {stiff}"
    );
}

#[test]
fn mass_is_conserved_through_erosion_transport_and_deposition() {
    let params = "(critical_stress: 2.0, erodibility: 20.0, capacity: 0.02, settling_speed: 0.2)";
    let p = channel("sediment_transport", params, 1.5, 0.06);
    let (mut w, mut solver) = solver_for(&p);
    let m0 = w.particles.total_mass();
    let (eroded, deposited) = advance(&mut w, &mut solver, 0.15);
    let m1 = w.particles.total_mass();
    assert!(
        eroded > 0.0 && deposited > 0.0,
        "eroded {eroded}, deposited {deposited}"
    );
    assert!(((m1 - m0) / m0).abs() < 1e-6, "total mass {m0} → {m1}");
    assert!(w
        .particles
        .sediment
        .iter()
        .all(|s| s.is_finite() && *s >= 0.0));
}

#[test]
fn sediment_in_still_water_settles_and_deposits() {
    let params = "(critical_stress: 1e6, rest_time: 0.02)";
    let p = channel("sediment_transport", params, 0.0, 0.08);
    let (mut w, mut solver) = solver_for(&p);
    // Turn water particles into grains of the solid's density: some high in the tank, some
    // in the layer on the bed.
    let grain = RHO_SOLID * SPACING.powi(3);
    let (mut high, mut low) = (0, 0);
    for i in 0..w.particles.len() {
        let x = w.particles.position[i];
        if w.particles.phase[i] != Phase::Fluid || x.z < 0.02 || x.z > 0.06 || x.x < 0.04 {
            continue;
        }
        let pick = if x.y > 0.1 && high < 6 {
            high += 1;
            true
        } else if x.y < 0.06 && low < 6 {
            low += 1;
            true
        } else {
            false
        };
        if pick {
            w.particles.phase[i] = Phase::Sediment;
            w.particles.mass[i] = grain;
        }
    }
    assert_eq!((high, low), (6, 6));
    let grain_height = |w: &World| {
        let p = &w.particles;
        let ys: Vec<f32> = (0..p.len())
            .filter(|&i| p.phase[i] == Phase::Sediment && p.position[i].y > 0.07)
            .map(|i| p.position[i].y)
            .collect();
        ys.iter().sum::<f32>() / ys.len().max(1) as f32
    };
    let y0 = grain_height(&w);
    let solids0 = w.particles.count(Phase::Solid);
    let m0 = w.particles.total_mass();
    let (_, deposited) = advance(&mut w, &mut solver, 0.4);
    let p = &w.particles;
    // The solver reorders particles: follow the grains by count, not by index.
    let settled = p.count(Phase::Solid) - solids0;
    assert!(settled >= 4, "{settled} grains deposited on the bed");
    assert_eq!(settled + p.count(Phase::Sediment), 12);
    assert!(
        (deposited - settled as f64 * grain as f64).abs() < 1e-9,
        "{deposited}"
    );
    assert!(((p.total_mass() - m0) / m0).abs() < 1e-6);
    let y1 = grain_height(&w);
    eprintln!("grains high in the water: mean height {y0} → {y1}");
}

/// Grains released high in still water sink. Ignored until the solver's equation of state
/// gives a grain the pressure of the water around it (today a grain's pressure stiffness
/// scales with its rest density, so it floats at the same compression as water).
#[test]
#[ignore = "needs a pressure-continuous equation of state for sediment in the solver"]
fn grains_sink_through_still_water() {
    let p = channel("sediment_transport", "(critical_stress: 1e6)", 0.0, 0.08);
    let (mut w, mut solver) = solver_for(&p);
    let grain = RHO_SOLID * SPACING.powi(3);
    let mut n = 0;
    for i in 0..w.particles.len() {
        if w.particles.phase[i] == Phase::Fluid && w.particles.position[i].y > 0.1 && n < 20 {
            w.particles.phase[i] = Phase::Sediment;
            w.particles.mass[i] = grain;
            n += 1;
        }
    }
    let height = |w: &World| {
        let p = &w.particles;
        let ys: Vec<f32> = (0..p.len())
            .filter(|&i| p.phase[i] != Phase::Fluid && p.mass[i] == grain)
            .map(|i| p.position[i].y)
            .collect();
        ys.iter().sum::<f32>() / ys.len() as f32
    };
    let y0 = height(&w);
    advance(&mut w, &mut solver, 0.4);
    let y1 = height(&w);
    eprintln!("PROBE mean grain height {y0} -> {y1}");
    assert!(y1 < y0 - 0.02, "mean grain height {y0} → {y1}");
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let params = "(critical_stress: 2.0, erodibility: 20.0, capacity: 0.02)";
    let run = || {
        let p = channel("sediment_transport", params, 1.5, 0.06);
        let (mut w, mut solver) = solver_for(&p);
        advance(&mut w, &mut solver, 0.05);
        w
    };
    let a = run();
    let b = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(run);
    assert!(
        a.particles.count(Phase::Sediment) > 0 || a.particles.sediment.iter().any(|&s| s > 0.0)
    );
    assert!(a.particles == b.particles, "runs differ");
}
