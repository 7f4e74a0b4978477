//! The guard stops a deliberately unstable run with an error that names the step, the time
//! and the particle.

mod common;

use spherode_core::{Error, Solver};

#[test]
fn guard_fires_on_an_unstable_setting() {
    let mut p = common::pipeline("dam_break");
    p.scene.domain.max.x = 0.12;
    // A stiff EOS stepped 50× past its CFL limit, with no damping.
    p.sph.eos = spherode_core::pipeline::StageSpec {
        kind: "tait".into(),
        params: ron::from_str("(speed_of_sound: Some(60.0), clamp_negative: false)").unwrap(),
    };
    p.sph.artificial_viscosity = 0.0;
    p.sph.time_step.adaptive = false;
    p.sph.time_step.dt = 2e-3;
    let reg = common::registry();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let mut err = None;
    for _ in 0..200 {
        if let Err(e) = solver.step(&mut world) {
            err = Some(e);
            break;
        }
    }
    match err {
        Some(Error::BlowUp {
            step,
            time,
            particle,
            reason,
        }) => {
            assert!(step >= 1 && time > 0.0);
            assert!(particle < world.particles.len());
            assert!(
                reason.contains("speed") || reason.contains("finite"),
                "{reason}"
            );
            let msg = Error::BlowUp {
                step,
                time,
                particle,
                reason,
            }
            .to_string();
            assert!(
                msg.contains(&format!("step {step}"))
                    && msg.contains(&format!("particle {particle}"))
            );
        }
        other => panic!("expected a blow-up, got {other:?}"),
    }
}

#[test]
fn a_stable_run_passes_the_guard() {
    let mut p = common::pipeline("dam_break");
    p.scene.domain.max.x = 0.12;
    let reg = common::registry();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    for _ in 0..30 {
        solver.step(&mut world).unwrap();
    }
}
