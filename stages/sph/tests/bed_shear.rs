//! Bed shear stress against laminar Couette flow, whose wall stress is known (τ = μU/H), and
//! the erosion rate of a bed in it against the chosen law, below, near and well above τc.
//!
//! The flow is the Couette solution laid on a particle lattice (a bed of solid particles
//! under water whose velocity grows linearly from 0 at the bed to U at height H), so the test
//! checks the measurement and the erosion step on a flow whose answer is exact.

use spherode_core::{ErosionContext, ErosionLaw, ErosionModel, Neighborhoods, Particles, Phase};
use spherode_core::{Vec3, Vec3A, World};
use spherode_sph::erosion::laws::{
    MeyerPeterMueller, MeyerPeterMuellerParams, Partheniades, PartheniadesParams,
};
use spherode_sph::erosion::{shear_field, ShearThreshold, StressParams};
use std::sync::Arc;

const S: f32 = 0.01;
const N: usize = 14;
/// Lid height above the bed particles' centres (m).
const H: f32 = 10.0 * S;
/// A viscous fluid (glycerol-like), so the flow is laminar at these speeds.
const MU: f32 = 1.0;

fn ctx() -> ErosionContext {
    ErosionContext {
        h: 2.0 * S,
        spacing: S,
        rest_density: 1000.0,
        viscosity: MU,
        gravity: Vec3::new(0.0, -9.81, 0.0),
    }
}

/// Three layers of bed (top at y = 0) under Couette flow u = U y/H along x.
fn couette(lid_speed: f32) -> World {
    let mut p = Particles::default();
    let m = 2650.0 * S * S * S;
    for j in 0..3 {
        for i in 0..N {
            for k in 0..N {
                let x = Vec3A::new(i as f32 * S, -(j as f32) * S, k as f32 * S);
                p.push(x, Vec3A::ZERO, m, Phase::Solid);
                let b = p.len() - 1;
                p.sediment[b] = m;
            }
        }
    }
    let layers = (H / S).round() as usize;
    for j in 1..=layers {
        for i in 0..N {
            for k in 0..N {
                let y = j as f32 * S;
                let x = Vec3A::new(i as f32 * S, y, k as f32 * S);
                let v = Vec3A::new(lid_speed * y / H, 0.0, 0.0);
                p.push(x, v, 1000.0 * S * S * S, Phase::Fluid);
            }
        }
    }
    World {
        particles: p,
        spacing: S,
        dt: 1e-3,
        ..Default::default()
    }
}

fn neighbors(p: &Particles) -> Neighborhoods {
    let mut nb = Neighborhoods::default();
    let h2 = (2.0 * S) * (2.0 * S);
    nb.reset(p.len());
    for i in 0..p.len() {
        for j in 0..p.len() {
            if (p.position[i] - p.position[j]).length_squared() < h2 {
                nb.indices.push(j as u32);
            }
        }
        nb.offsets[i + 1] = nb.indices.len() as u32;
    }
    nb
}

/// Exposed bed particles away from the patch's edges.
fn central(p: &Particles) -> Vec<usize> {
    let inside = |c: f32| c > 2.5 * S && c < (N as f32 - 3.5) * S;
    (0..p.len())
        .filter(|&i| {
            let x = p.position[i];
            p.phase[i] == Phase::Solid && x.y == 0.0 && inside(x.x) && inside(x.z)
        })
        .collect()
}

#[test]
fn bed_shear_in_couette_flow_is_mu_u_over_h() {
    for lid in [0.02, 0.05, 0.2] {
        let w = couette(lid);
        let nb = neighbors(&w.particles);
        let mut tau = vec![0.0; w.particles.len()];
        shear_field(
            &w.particles,
            &nb,
            &ctx(),
            &StressParams::default(),
            &mut tau,
        );
        let want = MU * lid / H;
        let centre = central(&w.particles);
        let mean = centre.iter().map(|&b| tau[b]).sum::<f32>() / centre.len() as f32;
        let worst = centre
            .iter()
            .map(|&b| (tau[b] / want - 1.0).abs())
            .fold(0.0f32, f32::max);
        eprintln!(
            "U = {lid} m/s: τ = {mean:.4} Pa (μU/H = {want:.4} Pa), worst {:.2} %",
            worst * 100.0
        );
        assert!(worst < 0.1, "U = {lid}: τ off μU/H by {worst}");
        // Interior particles see no fluid: no stress.
        assert!((0..w.particles.len())
            .filter(|&b| w.particles.position[b].y < -0.5 * S)
            .all(|b| tau[b] == 0.0));
    }
}

/// Mean erodible mass lost per area and second by the central bed under a lid at `lid`,
/// over 20 steps of the `shear_threshold` model eroding by `law`. The clay's M is that of a
/// very soft mud (0.05 kg/(m²·s)): natural clays' 1e-5–5e-4 would take hours to show.
fn measured_rate(law: Arc<dyn ErosionLaw>, lid: f32) -> f32 {
    let mut w = couette(lid);
    let nb = neighbors(&w.particles);
    let before = w.particles.sediment.clone();
    let model = ShearThreshold::with_law(StressParams::default(), law).unwrap();
    // Long steps: a particle's erodible mass is an f32, so each step's loss must stay well
    // above its round-off (1e-7 of the mass) to be counted.
    let (steps, dt) = (20, 1e-2);
    for _ in 0..steps {
        model.update(&mut w, &nb, &ctx(), dt);
    }
    let centre = central(&w.particles);
    let lost: f32 = centre
        .iter()
        .map(|&b| before[b] - w.particles.sediment[b])
        .sum();
    lost / (centre.len() as f32 * S * S * steps as f32 * dt)
}

#[test]
fn the_bed_erodes_at_the_rate_of_its_law_below_near_and_above_critical() {
    let clay = Partheniades::new(PartheniadesParams {
        critical_stress: 0.5,
        erosion_rate: 0.05,
    })
    .unwrap();
    let sand = MeyerPeterMueller::new(MeyerPeterMuellerParams::default()).unwrap();
    let laws: [(&str, Arc<dyn ErosionLaw>); 2] = [
        ("partheniades", Arc::new(clay)),
        ("meyer_peter_mueller", Arc::new(sand)),
    ];
    for (name, law) in laws {
        let tau_c = law.critical_stress();
        for ratio in [0.5, 1.5, 4.0] {
            // The lid speed that puts τ = ratio·τc on the bed.
            let lid = ratio * tau_c * H / MU;
            let got = measured_rate(law.clone(), lid);
            let mut want = [0.0];
            law.rates(&[ratio * tau_c], &mut want);
            eprintln!(
                "{name}: τ/τc = {ratio}: E = {got:.3e} kg/(m²·s), law {:.3e}",
                want[0]
            );
            if ratio < 1.0 {
                assert_eq!(got, 0.0, "{name}: a bed below τc eroded");
            } else {
                assert!(
                    (got / want[0] - 1.0).abs() < 0.1,
                    "{name} at τ/τc = {ratio}: {got} against {}",
                    want[0]
                );
            }
        }
    }
}
