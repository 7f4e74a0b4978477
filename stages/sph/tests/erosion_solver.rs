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

fn eroded_by(kind: &str, bed: (f32, f32), speed: f32, t: f64) -> (f64, World) {
    let mut p = channel(kind, "()", speed, 0.06);
    material(&mut p, bed.0, bed.1);
    let (mut w, mut solver) = solver_for(&p);
    let before = w.clone();
    advance(&mut w, &mut solver, t);
    (bed_spent(&before, &w), w)
}

#[test]
fn nothing_erodes_below_a_critical_stress_the_flow_never_reaches() {
    let (spent, w) = eroded_by("shear_threshold", (1e6, 10.0), 1.5, 0.1);
    assert_eq!(spent, 0.0);
    assert_eq!(w.particles.count(Phase::Sediment), 0);
}

#[test]
fn faster_inflow_erodes_more_and_a_stronger_bed_less() {
    let soft = (5.0, 10.0);
    let (slow, _) = eroded_by("shear_threshold", soft, 0.5, 0.1);
    let (fast, w) = eroded_by("shear_threshold", soft, 1.5, 0.1);
    assert!(slow > 0.0 && fast > 1.5 * slow, "slow {slow}, fast {fast}");
    let _ = w;
    let (tough, _) = eroded_by("shear_threshold", (20.0, 10.0), 1.5, 0.1);
    let (stiff, _) = eroded_by("shear_threshold", (5.0, 2.5), 1.5, 0.1);
    assert!(
        tough < fast && stiff < fast,
        "fast {fast}, tough {tough}, stiff {stiff}"
    );
}

/// The solver builds its model through `create_model`: the solid's material numbers reach
/// it when the model's params leave them out (as `--set scene.solids[0].material...` does).
#[test]
fn the_solid_material_sets_the_solver_model_critical_stress() {
    let run = |critical_stress: f32| {
        let mut p = channel("shear_threshold", "()", 1.5, 0.06);
        material(&mut p, critical_stress, 10.0);
        let (mut w, mut solver) = solver_for(&p);
        let before = w.clone();
        advance(&mut w, &mut solver, 0.1);
        bed_spent(&before, &w)
    };
    assert_eq!(run(1e6), 0.0);
    let soft = run(5.0);
    assert!(soft > 0.0, "a soft material eroded {soft}");
}

/// Largest relative difference between each static particle's ψ and the Akinci volume
/// ρ0 / Σ_k W_bk over static neighbours with the density kernel `kernel`.
fn psi_error(w: &World, kernel: &str) -> f32 {
    use spherode_sph::{KernelImpl, SphKernel};
    let mut reg = spherode_core::Registry::new();
    spherode_sph::register_builtin(&mut reg);
    let stage = reg
        .create::<spherode_core::registry::KernelKind>(kernel, &ron::Value::Unit)
        .unwrap();
    let k = KernelImpl::from_kernel(stage.as_ref(), 2.0 * SPACING);
    let q = &w.particles;
    let fixed: Vec<usize> = (0..q.len()).filter(|&i| !q.phase[i].is_dynamic()).collect();
    let mut worst = 0.0f32;
    // Solids carry Akinci's own ψ; the domain's wall layers carry the calibrated weight.
    for &b in fixed.iter().filter(|&&b| q.phase[b] == Phase::Solid) {
        let sum: f32 = fixed
            .iter()
            .map(|&j| {
                let r2 = (q.position[b] - q.position[j]).length_squared();
                k.w(r2.sqrt(), r2)
            })
            .sum();
        let want = RHO0 / sum;
        worst = worst.max((q.psi[b] - want).abs() / want);
    }
    worst
}

/// After steps that detach and deposit particles, every static particle's ψ is re-derived
/// with the solver's density kernel (here the cubic spline, so the models' own poly6 ψ of a
/// deposited grain would not do, and neither would the stale ψ of its neighbours).
#[test]
fn psi_is_rederived_with_the_density_kernel_after_erosion_changes() {
    let kernel = "cubic_spline";
    // Detachment: a soft bed under a fast flow.
    let mut p = channel("shear_threshold", "()", 1.5, 0.06);
    material(&mut p, 5.0, 200.0);
    p.sph.kernels.density = kernel.into();
    let (mut w, mut solver) = solver_for(&p);
    advance(&mut w, &mut solver, 0.1);
    solver.settle_walls(&mut w);
    assert!(w.particles.count(Phase::Sediment) > 0, "nothing detached");
    let q = &w.particles;
    assert!((0..q.len())
        .filter(|&i| q.phase[i] == Phase::Sediment)
        .all(|i| q.psi[i] == 0.0));
    let e = psi_error(&w, kernel);
    assert!(e < 1e-4, "ψ off by {e} (relative) after detachment");
    // Deposition: grains laid in the water on the bed of a still tank.
    let mut p = channel("sediment_transport", "(rest_time: 0.02)", 0.0, 0.08);
    material(&mut p, 1e6, 1.0);
    p.sph.kernels.density = kernel.into();
    let (mut w, mut solver) = solver_for(&p);
    let grain = RHO_SOLID * SPACING.powi(3);
    let mut n = 0;
    for i in 0..w.particles.len() {
        let x = w.particles.position[i];
        if w.particles.phase[i] == Phase::Fluid && x.y < 0.06 && n < 8 {
            w.particles.phase[i] = Phase::Sediment;
            w.particles.mass[i] = grain;
            n += 1;
        }
    }
    let solids0 = w.particles.count(Phase::Solid);
    advance(&mut w, &mut solver, 0.2);
    solver.settle_walls(&mut w);
    let settled = w.particles.count(Phase::Solid) - solids0;
    assert!(settled > 0, "no grain deposited");
    let e = psi_error(&w, kernel);
    assert!(e < 1e-4, "ψ off by {e} (relative) after {settled} deposits");
}

#[test]
fn mass_is_conserved_through_erosion_transport_and_deposition() {
    let params = "(capacity: 0.02, settling_speed: 0.2)";
    let mut p = channel("sediment_transport", params, 1.5, 0.06);
    material(&mut p, 2.0, 20.0);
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
    let mut p = channel("sediment_transport", "(rest_time: 0.02)", 0.0, 0.08);
    material(&mut p, 1e6, 1.0);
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

// Grains sinking through still water, at the Ferguson–Church speed: tests/settling.rs.

#[test]
fn the_same_seed_gives_the_same_run() {
    let run = || {
        let mut p = channel("sediment_transport", "(capacity: 0.02)", 1.5, 0.06);
        material(&mut p, 2.0, 20.0);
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
