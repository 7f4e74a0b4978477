//! Without surface tension a CPU step leaves the fluid's colour-field normals out of its
//! force loop, and `Solver::sync` fills them before outputs read them: they must be the
//! colour field's gradient at the particles as they are, and computing them must change
//! nothing the run does.

mod common;

use spherode_core::{Phase, Solver, World};
use spherode_sph::kernels::{FixedKernel, Poly6, SphKernel};

/// n_i = Σ_j (m_j/ρ_j) ∇W(x_i − x_j) over every fluid particle j, by brute force.
fn brute_force_normals(w: &World, h: f32) -> Vec<glam::Vec3A> {
    let k = Poly6::new(h);
    let p = &w.particles;
    let fluid: Vec<usize> = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Fluid)
        .collect();
    fluid
        .iter()
        .map(|&i| {
            fluid.iter().fold(glam::Vec3A::ZERO, |n, &j| {
                let d = p.position[i] - p.position[j];
                n + k.grad(d, d.length()) * (p.mass[j] / p.density[j])
            })
        })
        .collect()
}

#[test]
fn sync_fills_the_colour_field_normals_that_the_steps_leave_out() {
    let p = common::free_blob(8, glam::Vec3::new(0.3, 0.0, 0.0));
    // No tension, and the default colour-field kernel, poly6.
    assert_eq!(p.sph.surface_tension.coefficient, 0.0);
    let reg = common::registry();
    let h = spherode_sph::setup::SphSetup::resolve(&p, &reg).unwrap().h;
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let mark = glam::Vec3A::splat(7.0);
    world.particles.normal.iter_mut().for_each(|n| *n = mark);
    for _ in 0..10 {
        solver.step(&mut world).unwrap();
    }
    // The steps did not write them.
    assert!(world.particles.normal.iter().all(|&n| n == mark));
    solver.sync(&mut world).unwrap();
    let want = brute_force_normals(&world, h);
    let scale = want.iter().map(|n| n.length()).fold(0.0f32, f32::max);
    assert!(scale > 0.0, "the blob has a surface");
    let fluid = (0..world.particles.len()).filter(|&i| world.particles.phase[i] == Phase::Fluid);
    let mut worst = 0.0f32;
    for (i, n) in fluid.zip(&want) {
        worst = worst.max((world.particles.normal[i] - *n).length());
    }
    assert!(worst <= 1e-4 * scale, "normals off by {worst} (of {scale})");
}

#[test]
fn syncing_every_step_changes_no_bit_of_the_run() {
    let p = common::free_blob(8, glam::Vec3::new(0.3, 0.0, 0.0));
    let reg = common::registry();
    let (mut a, mut sa) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let (mut b, mut sb) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    for _ in 0..30 {
        sa.step(&mut a).unwrap();
        sb.step(&mut b).unwrap();
        sb.sync(&mut b).unwrap();
    }
    assert_eq!(a.particles.position, b.particles.position);
    assert_eq!(a.particles.velocity, b.particles.velocity);
}

/// Against a clamp face the normals include the mirror images of the neighbours, as the
/// force loop's do: the same state evaluated once with surface tension (the force loop sums
/// the colour field) and once without (`sync` does) gives the same normals.
#[test]
fn the_normals_sync_fills_are_the_force_loops_at_a_clamp_face() {
    let mut p = common::free_blob(8, glam::Vec3::ZERO);
    // The box is the blob's own: every side is a clamp face within reach.
    let l = 8.0 * p.scene.spacing;
    p.scene.domain = spherode_core::Aabb::new(glam::Vec3::ZERO, glam::Vec3::splat(l));
    let reg = common::registry();
    let (mut plain_world, mut plain) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    for _ in 0..5 {
        plain.step(&mut plain_world).unwrap();
    }
    let mut tense = p.clone();
    tense.sph.surface_tension.coefficient = 0.07;
    let (_, mut tension) = spherode_sph::cpu_start(&tense, &reg, &[]).unwrap();
    let mut tense_world = plain_world.clone();
    plain.evaluate(&mut plain_world);
    tension.evaluate(&mut tense_world);
    let pw = &plain_world.particles;
    let scale = pw.normal.iter().map(|n| n.length()).fold(0.0f32, f32::max);
    assert!(scale > 0.0);
    let worst = pw
        .normal
        .iter()
        .zip(&tense_world.particles.normal)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0f32, f32::max);
    assert!(worst <= 1e-5 * scale, "normals off by {worst} (of {scale})");
}
