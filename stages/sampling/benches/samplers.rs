//! Samples per second of every sampler on the Stanford bunny (28,576 triangles).
//!
//! Targets from the issue: `alias` ≥ 25 M samples/s for 4 M samples with normals on two
//! threads, `poisson_disk` 100k points in ≤ 1.5 s. `seed_linear` walks all triangles per
//! sample, so it runs on fewer samples to keep the bench short; throughput is per sample.

use criterion::{criterion_main, Criterion, Throughput};
use spherode_core::{Mesh, NormalSource, SampleRequest, Sampler};
use spherode_sampling::{load_mesh, PickMethod, PoissonDiskSampler, SurfaceSampler, VolumeSampler};
use std::path::Path;
use std::time::Duration;

fn bunny() -> Mesh {
    load_mesh(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/bunny.obj"
    )))
    .expect("assets/bunny.obj")
}

fn request(count: usize, spacing: Option<f32>) -> SampleRequest {
    SampleRequest {
        count,
        spacing,
        seed: 42,
        normals: NormalSource::Face,
    }
}

fn surface(c: &mut Criterion) {
    let mesh = bunny();
    let mut g = c.benchmark_group("surface");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for (method, count) in [
        (PickMethod::Alias, 4_000_000),
        (PickMethod::Cdf, 4_000_000),
        (PickMethod::SeedLinear, 20_000),
    ] {
        let sampler = SurfaceSampler { method };
        let req = request(count, None);
        g.throughput(Throughput::Elements(count as u64));
        g.bench_function(format!("{}/{count}", method.name()), |b| {
            b.iter(|| sampler.sample(&mesh, &req).unwrap())
        });
    }
    let vertex = SampleRequest {
        normals: NormalSource::Vertex,
        ..request(4_000_000, None)
    };
    g.throughput(Throughput::Elements(vertex.count as u64));
    g.bench_function("alias_vertex_normals/4000000", |b| {
        b.iter(|| {
            SurfaceSampler {
                method: PickMethod::Alias,
            }
            .sample(&mesh, &vertex)
            .unwrap()
        })
    });
    g.finish();
}

fn blue_noise_and_volume(c: &mut Criterion) {
    let mesh = bunny();
    let mut g = c.benchmark_group("solid");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8));
    g.throughput(Throughput::Elements(100_000));
    g.bench_function("poisson_disk/100000", |b| {
        b.iter(|| {
            PoissonDiskSampler::default()
                .sample(&mesh, &request(100_000, None))
                .unwrap()
        })
    });
    // A hundredth of the longest side: a lattice of about 100 × 100 × 80 points.
    let spacing = mesh.bounds().size().max_element() / 100.0;
    g.bench_function("volume/size_over_100", |b| {
        b.iter(|| {
            VolumeSampler::default()
                .sample(&mesh, &request(0, Some(spacing)))
                .unwrap()
        })
    });
    g.finish();
}

/// criterion's entry point; in a private module because `criterion_group!` makes a `pub fn`
/// that is no API of this bench.
mod harness {
    criterion::criterion_group!(benches, super::surface, super::blue_noise_and_volume);
}
criterion_main!(harness::benches);
