//! The wgpu solver's grid (count, three-pass scan, scatter, each cell's slice ordered by
//! index) against a counting sort on the CPU with the same cell arithmetic: random points,
//! points crowded into a corner (most cells empty, a scan over many blocks) and every point
//! in one cell.

use glam::Vec3A;
use spherode_core::pipeline::BoundaryKind;
use spherode_core::{Aabb, Particles, Phase, Pipeline, Vec3, World};
use spherode_gpu::sph::{GridSnapshot, WgpuSolver};
use spherode_sph::SphSetup;

/// The grid the device should build: cell of each point, counts, exclusive prefix sums,
/// and each cell's points in ascending index order.
fn cpu_grid(points: &[Vec3A], g: &GridSnapshot) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let cells = (g.dims.x * g.dims.y * g.dims.z) as usize;
    let max = g.dims.as_ivec3() - glam::IVec3::ONE;
    let cell_of: Vec<usize> = points
        .iter()
        .map(|x| {
            let c = ((Vec3::from(*x) - g.origin) / g.cell)
                .floor()
                .as_ivec3()
                .clamp(glam::IVec3::ZERO, max)
                .as_uvec3();
            (c.x + g.dims.x * (c.y + g.dims.y * c.z)) as usize
        })
        .collect();
    let mut count = vec![0u32; cells];
    for &c in &cell_of {
        count[c] += 1;
    }
    let mut start = vec![0u32; cells];
    let mut run = 0;
    for (s, c) in start.iter_mut().zip(&count) {
        *s = run;
        run += c;
    }
    let mut fill = start.clone();
    let mut sorted = vec![0u32; points.len()];
    for (i, &c) in cell_of.iter().enumerate() {
        sorted[fill[c] as usize] = i as u32;
        fill[c] += 1;
    }
    (start, count, sorted)
}

fn check(name: &str, points: Vec<Vec3A>) {
    let mut p = Pipeline::default();
    p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::ONE);
    p.scene.spacing = 0.01;
    // The set-up wants a fluid block; the world below is the test's own points.
    p.scene.fluid = vec![spherode_core::pipeline::FluidBlock {
        min: Vec3::ZERO,
        max: Vec3::splat(0.1),
        velocity: Vec3::ZERO,
        jitter: 0.0,
    }];
    p.sph.boundary.kind = BoundaryKind::Clamp;
    let reg = spherode_run::builtin_registry();
    let setup = SphSetup::resolve(&p, &reg).unwrap();
    let mut particles = Particles::default();
    for x in &points {
        particles.push(*x, Vec3A::ZERO, 1e-3, Phase::Fluid);
    }
    let world = World {
        particles,
        time: 0.0,
        step: 0,
        dt: 1e-4,
        domain: Some(p.scene.domain),
        spacing: p.scene.spacing,
    };
    let solver = WgpuSolver::new(setup, &world).unwrap();
    let g = solver.grid().unwrap();
    let (start, count, sorted) = cpu_grid(&points, &g);
    let cells = count.len();
    assert!(
        cells > 256 * 256,
        "{name}: {cells} cells, one scan block level only"
    );
    assert_eq!(g.cell_count, count, "{name}: counts");
    assert_eq!(g.cell_start, start, "{name}: prefix sums");
    assert_eq!(g.sorted, sorted, "{name}: sorted indices");
    let empty = count.iter().filter(|&&c| c == 0).count();
    eprintln!(
        "{name}: {} points in {cells} cells ({empty} empty) match the CPU's sort",
        points.len()
    );
}

#[test]
fn the_device_grid_matches_a_cpu_counting_sort() {
    let adapter = spherode_gpu::context().err().map(|e| e.to_string());
    if !spherode_tests::gpu_available_or_skip("device grid", adapter.as_deref()) {
        return;
    }
    // A fixed LCG: the same points every run.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut unit = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 40) as f32) / (1u64 << 24) as f32
    };
    let random: Vec<Vec3A> = (0..20_000)
        .map(|_| Vec3A::new(unit(), unit(), unit()) * 0.999)
        .collect();
    check("random", random);
    let corner: Vec<Vec3A> = (0..5_000)
        .map(|_| Vec3A::new(unit(), unit(), unit()) * 0.1)
        .collect();
    check("crowded into a corner", corner);
    let one_cell: Vec<Vec3A> = (0..3_000)
        .map(|_| Vec3A::splat(0.5) + Vec3A::new(unit(), unit(), unit()) * 0.001)
        .collect();
    check("all in one cell", one_cell);
}
