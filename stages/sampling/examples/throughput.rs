//! Quick release-mode throughput of every sampler on the bunny, one line each:
//! `cargo run --release -p spherode-sampling --example throughput [threads]`.
//! (The criterion bench `samplers` measures the same with statistics.) The CPU seconds the
//! process used are printed beside the wall time: on a shared, loaded machine they show what
//! the code costs when the wall clock mostly shows the neighbours.

use spherode_core::{NormalSource, SampleRequest, Sampler};
use spherode_sampling::{load_mesh, PickMethod, PoissonDiskSampler, SurfaceSampler, VolumeSampler};
use std::path::Path;
use std::time::Instant;

fn main() {
    let threads = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    let mesh = load_mesh(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/bunny.obj"
    )))
    .expect("assets/bunny.obj");
    let req = |count, normals| SampleRequest {
        count,
        spacing: None,
        seed: 1,
        normals,
    };
    let spacing = mesh.bounds().size().max_element() / 100.0;
    let runs: Vec<(&str, Box<dyn Sampler>, SampleRequest)> = vec![
        (
            "alias",
            Box::new(SurfaceSampler {
                method: PickMethod::Alias,
            }),
            req(4_000_000, NormalSource::Face),
        ),
        (
            "alias (vertex normals)",
            Box::new(SurfaceSampler {
                method: PickMethod::Alias,
            }),
            req(4_000_000, NormalSource::Vertex),
        ),
        (
            "cdf",
            Box::new(SurfaceSampler {
                method: PickMethod::Cdf,
            }),
            req(4_000_000, NormalSource::Face),
        ),
        (
            "seed_linear",
            Box::new(SurfaceSampler {
                method: PickMethod::SeedLinear,
            }),
            req(20_000, NormalSource::Face),
        ),
        (
            "poisson_disk",
            Box::new(PoissonDiskSampler::default()),
            req(100_000, NormalSource::Face),
        ),
        (
            "volume",
            Box::new(VolumeSampler::default()),
            SampleRequest {
                spacing: Some(spacing),
                ..req(0, NormalSource::Face)
            },
        ),
    ];
    println!(
        "bunny: {} triangles, {threads} threads",
        mesh.triangles.len()
    );
    pool.install(|| {
        for (name, sampler, request) in runs {
            let (mut best, mut best_cpu) = (f64::INFINITY, f64::INFINITY);
            let mut points = 0;
            for _ in 0..3 {
                let (t, c) = (Instant::now(), cpu_seconds());
                let s = sampler.sample(&mesh, &request).expect("sampling");
                best = best.min(t.elapsed().as_secs_f64());
                best_cpu = best_cpu.min(cpu_seconds() - c);
                points = s.cloud.len();
            }
            println!(
                "{name:24} {points:>9} points  {best:>7.3} s wall {:>8.2} M/s   {best_cpu:>7.3} s cpu {:>8.2} M/cpu-s",
                points as f64 / best / 1e6,
                points as f64 / best_cpu / 1e6
            );
        }
    });
}

/// User + system CPU time of this process so far (Linux `/proc/self/stat`, 100 ticks/s).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    // Fields 14 and 15 (utime, stime) are the 12th and 13th after the command name.
    let tick = |k: usize| {
        f.get(k)
            .and_then(|x| x.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (tick(11) + tick(12)) / 100.0
}
