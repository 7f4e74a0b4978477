//! The same seed gives bit-identical worlds on 1 and 2 threads, and a world handed to a new
//! solver mid-run (a checkpoint) continues exactly as the uninterrupted run.

mod common;

use glam::Vec3;
use spherode_core::{Pipeline, Solver, World};
use spherode_sph::CpuSolver;

fn scene() -> Pipeline {
    let mut p = common::pipeline("dam_break");
    p.scene.domain.max.x = 0.12;
    p.sph.reorder_every = 7;
    p
}

fn run(p: &Pipeline, threads: usize, steps: u64) -> World {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let reg = common::registry();
        let (mut world, mut solver) = spherode_sph::cpu_start(p, &reg, &[]).unwrap();
        for _ in 0..steps {
            solver.step(&mut world).unwrap();
        }
        world
    })
}

#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    // WCSPH's lists ascending, DFSPH's in the search's cell order: both the same on any
    // number of threads.
    for solver in ["wcsph", "dfsph"] {
        let mut p = scene();
        p.sph.pressure_solver.kind = solver.into();
        let (a, b) = (run(&p, 1, 40), run(&p, 2, 40));
        assert!(a.particles.velocity.iter().any(|v| v.length() > 0.0));
        assert_eq!(a, b, "{solver}");
    }
}

#[test]
fn all_searches_and_integrators_give_identical_or_sane_runs() {
    let mut p = scene();
    let reference = run(&p, 2, 15);
    for search in ["hash_grid", "brute_force"] {
        p.sph.neighbor_search.kind = search.into();
        p.sph.reorder_every = 0;
        let mut q = scene();
        q.sph.reorder_every = 0;
        let (w, r) = (run(&p, 2, 15), run(&q, 2, 15));
        assert_eq!(
            w, r,
            "{search} equals sorted_grid on the same particle order"
        );
    }
    for integ in ["symplectic_euler", "velocity_verlet"] {
        let mut q = scene();
        q.sph.integrator.kind = integ.into();
        let w = run(&q, 2, 15);
        let (x, y) = (
            w.particles.kinetic_energy(),
            reference.particles.kinetic_energy(),
        );
        assert!(
            (x - y).abs() <= 0.2 * y,
            "{integ}: kinetic energy {x} vs {y}"
        );
    }
}

#[test]
fn a_verlet_skin_changes_no_bit_of_the_run() {
    // Every integrator, with the reorders every 7 steps: the run with a skin is the run
    // without one. An implicit solver takes no skin: it searches every step, its lists in
    // the search's cell order (a skin's, found in a wider search's cells, would come in
    // another order and so round its sums differently).
    let reg = common::registry();
    for (integrator, solver) in [
        ("leapfrog", "wcsph"),
        ("symplectic_euler", "wcsph"),
        ("velocity_verlet", "wcsph"),
        ("leapfrog", "dfsph"),
    ] {
        let mut runs = Vec::new();
        for skin in [0.0, 0.1, 0.3] {
            let mut p = scene();
            p.sph.integrator.kind = integrator.into();
            p.sph.pressure_solver.kind = solver.into();
            p.sph.neighbor_skin = skin;
            let (mut world, mut s) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
            for _ in 0..60 {
                s.step(&mut world).unwrap();
            }
            runs.push((world, s.list_sources()));
        }
        let (plain, _) = &runs[0];
        assert!(plain.particles.velocity.iter().any(|v| v.length() > 0.1));
        for (world, (searches, reuses)) in &runs[1..] {
            assert_eq!(world, plain, "{integrator}, {solver}");
            if solver == "dfsph" {
                assert_eq!(*reuses, 0, "{solver} reused a skin's candidates");
            } else {
                // The skin served most evaluations (with a reorder every 7 steps, 2 in 7 search
                // anyway).
                assert!(
                    *reuses > *searches,
                    "{integrator}: {searches} searches, {reuses} reuses"
                );
            }
        }
    }
}

#[test]
fn resume_equals_uninterrupted() {
    let p = scene();
    let reg = common::registry();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    for _ in 0..20 {
        solver.step(&mut world).unwrap();
    }
    // The checkpoint: the world alone, through serde, into a fresh solver.
    let text = ron::to_string(&world).unwrap();
    let mut resumed: World = ron::from_str(&text).unwrap();
    assert_eq!(resumed, world, "World round-trips through RON exactly");
    let mut fresh = CpuSolver::from_pipeline(&p, &reg).unwrap();
    for _ in 0..15 {
        solver.step(&mut world).unwrap();
        fresh.step(&mut resumed).unwrap();
    }
    assert_eq!(world, resumed);
    let _ = Vec3::ZERO;
}

/// `prepare` fills a fresh world's derived state without advancing it (what the app does
/// before frame 0 and before handing the world to another backend), and a prepared world
/// then steps like a fresh one.
#[test]
fn prepare_fills_a_fresh_world_without_stepping_it() {
    let p = scene();
    let reg = common::registry();
    let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    world.particles.psi.iter_mut().for_each(|x| *x = 0.0);
    solver.prepare(&mut world).unwrap();
    assert_eq!((world.step, world.time), (0, 0.0));
    let q = &world.particles;
    assert!((0..q.len())
        .filter(|&i| !q.phase[i].is_dynamic())
        .all(|i| q.psi[i] > 0.0));
    assert!((0..q.len())
        .filter(|&i| q.phase[i].is_dynamic())
        .all(|i| q.density[i] > 0.0 && q.acceleration[i].is_finite()));
    let fresh = run(&p, 2, 20);
    for _ in 0..20 {
        solver.step(&mut world).unwrap();
    }
    let ke = |w: &World| -> f64 {
        w.particles
            .velocity
            .iter()
            .map(|v| v.length_squared() as f64)
            .sum()
    };
    let (a, b) = (ke(&fresh), ke(&world));
    assert!(a > 0.0 && ((a - b) / a).abs() < 1e-3, "kinetic {a} vs {b}");
}
