//! Splats per second for every renderer: 1M splats on a sphere filling a 1280×720 frame
//! (the figure the issue asks for; `spherode bench render` prints the same table).

use criterion::{criterion_main, Criterion, Throughput};
use spherode_core::registry::RendererKind;
use spherode_core::{Error, Lighting, Registry};
use std::time::Duration;

fn renderers(c: &mut Criterion) {
    let n = std::env::var("SPHERODE_BENCH_SPLATS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let (splats, camera) = spherode_render::scenes::bench_scene(n, 1280, 720);
    let lighting = Lighting::default();
    let mut reg = Registry::new();
    spherode_render::register_builtin(&mut reg);
    let mut group = c.benchmark_group("render_1280x720");
    group.throughput(Throughput::Elements(n as u64));
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(5));
    for name in reg.names::<RendererKind>() {
        let mut r = match reg.create::<RendererKind>(&name, &ron::Value::Unit) {
            Ok(r) => r,
            Err(Error::Gpu(msg)) => {
                eprintln!("skipping {name}: {msg}");
                continue;
            }
            Err(e) => panic!("{name}: {e}"),
        };
        group.bench_function(format!("{name}/{n}"), |b| {
            b.iter(|| r.render(&splats, &camera, &lighting).expect("render"))
        });
    }
    group.finish();
}

/// criterion's entry point; in a private module because `criterion_group!` makes a `pub fn`
/// that is no API of this bench.
mod harness {
    criterion::criterion_group!(benches, super::renderers);
}
criterion_main!(harness::benches);
