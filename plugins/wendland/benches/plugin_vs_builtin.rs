//! Cost of a plugin kernel in the SPH solver, against built-in kernels.
//!
//! Steps the 32k-particle benchmark scene (`pipelines/bench_32k.ron`, fixed dt so every
//! variant does the same work per step) on the CPU solver with
//! - the shipped Müller kernels (poly6 / spiky / viscosity / poly6, all built in) and the
//!   same roles with `wendland.c2` for density, pressure and surface tension;
//! - every role `cubic_spline` (built in, monomorphized) and every role `wendland.c2`
//!   (loaded from the cdylib, tabulated once by the solver).
//!
//! `cargo bench -p spherode-plugin-wendland` (builds the cdylib it loads).

use criterion::{criterion_main, Criterion};
use spherode_core::pipeline::load_pipeline;
use spherode_core::plugin_host::load_plugin;
use spherode_core::{Pipeline, Registry, Solver};
use std::path::{Path, PathBuf};
use std::time::Duration;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The plugin library cargo built beside this bench (in the profile folder or its `deps/`).
fn plugin_library() -> PathBuf {
    let exe = std::env::current_exe().expect("bench path");
    let deps = exe.parent().expect("deps folder");
    let name = format!(
        "{}spherode_plugin_wendland{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    [
        deps.join(&name),
        deps.parent().expect("profile folder").join(&name),
    ]
    .into_iter()
    .find(|p| p.is_file())
    .expect("the wendland cdylib is built with this bench")
}

fn variant(
    base: &Pipeline,
    density: &str,
    pressure: &str,
    viscosity: &str,
    tension: &str,
) -> Pipeline {
    let mut p = base.clone();
    let k = &mut p.sph.kernels;
    (k.density, k.pressure, k.viscosity, k.surface_tension) = (
        density.into(),
        pressure.into(),
        viscosity.into(),
        tension.into(),
    );
    p.sph.time_step.adaptive = false;
    p.sph.time_step.dt = 2e-4;
    p
}

fn bench(c: &mut Criterion) {
    let base = load_pipeline(&root().join("pipelines/bench_32k.ron")).expect("bench pipeline");
    let mut reg = Registry::new();
    spherode_sph::register_builtin(&mut reg);
    load_plugin(&plugin_library(), &mut reg).expect("load the wendland plugin");
    let w = "wendland.c2";
    let variants = [
        (
            "mueller_builtin",
            variant(&base, "poly6", "spiky", "viscosity", "poly6"),
        ),
        (
            "mueller_roles_wendland_plugin",
            variant(&base, w, w, "viscosity", w),
        ),
        (
            "cubic_spline_builtin",
            variant(
                &base,
                "cubic_spline",
                "cubic_spline",
                "cubic_spline",
                "cubic_spline",
            ),
        ),
        ("wendland_plugin", variant(&base, w, w, w, w)),
    ];
    let mut group = c.benchmark_group("sph_step_32k");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(8));
    for (name, p) in &variants {
        let (mut world, mut solver) = spherode_sph::cpu_start(p, &reg, &[]).expect("world");
        group.bench_function(*name, |b| b.iter(|| solver.step(&mut world).expect("step")));
    }
    group.finish();
}

/// criterion's entry point; in a private module because `criterion_group!` makes a `pub fn`
/// that is no API of this bench.
mod harness {
    criterion::criterion_group!(benches, super::bench);
}
criterion_main!(harness::benches);
