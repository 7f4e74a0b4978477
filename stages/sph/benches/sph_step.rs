//! Criterion benchmark of whole solver steps on `bench_32k`, per neighbor search, plus the
//! neighbor searches alone on the same 32,768 fluid positions.

use criterion::{criterion_main, BenchmarkId, Criterion, Throughput};
use spherode_core::pipeline::StageSpec;
use spherode_core::registry::NeighborSearchKind;
use spherode_core::{Neighborhoods, Phase, Registry, Solver};
use spherode_sph::bench;

fn registry() -> Registry {
    let mut r = Registry::new();
    spherode_sph::register_builtin(&mut r);
    r
}

fn steps(c: &mut Criterion) {
    let reg = registry();
    let base = bench::bench_32k().expect("bench_32k parses");
    let mut g = c.benchmark_group("sph_step_32k");
    g.sample_size(20);
    for search in ["sorted_grid", "hash_grid"] {
        let mut p = base.clone();
        if p.sph.neighbor_search.kind != search {
            // Another search: its own default params, not the pipeline's.
            p.sph.neighbor_search = StageSpec::named(search);
        }
        let (mut world, mut solver) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
        let fluid = world.particles.count(Phase::Fluid) as u64;
        for _ in 0..5 {
            solver.step(&mut world).unwrap();
        }
        g.throughput(Throughput::Elements(fluid));
        g.bench_function(BenchmarkId::from_parameter(search), |b| {
            b.iter(|| solver.step(&mut world).unwrap());
        });
    }
    g.finish();
}

fn searches(c: &mut Criterion) {
    let reg = registry();
    let p = bench::bench_32k().unwrap();
    let (world, _) = spherode_sph::cpu_start(&p, &reg, &[]).unwrap();
    let pos: Vec<_> = (0..world.particles.len())
        .filter(|&i| world.particles.phase[i] == Phase::Fluid)
        .map(|i| world.particles.position[i])
        .collect();
    let h = p.sph.support_ratio * p.scene.spacing;
    let mut g = c.benchmark_group("neighbor_search_32k");
    g.sample_size(20);
    g.throughput(Throughput::Elements(pos.len() as u64));
    for name in ["sorted_grid", "hash_grid"] {
        let spec = &p.sph.neighbor_search;
        let params = if spec.kind == name {
            spec.params.clone()
        } else {
            ron::Value::Unit
        };
        let mut s = reg.create::<NeighborSearchKind>(name, &params).unwrap();
        let mut out = Neighborhoods::default();
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| s.find(&pos, h, &mut out))
        });
    }
    g.finish();
}

/// criterion's entry point; in a private module because `criterion_group!` makes a `pub fn`
/// that is no API of this bench.
mod harness {
    criterion::criterion_group!(benches, super::steps, super::searches);
}
criterion_main!(harness::benches);
