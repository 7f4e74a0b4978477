//! `spherode bench render`: splats per second for every renderer on the same scene.

use spherode_core::pipeline::StageSpec;
use spherode_core::registry::RendererKind;
use spherode_core::{Error, Lighting, Registry};
use std::time::Instant;

/// Options of `spherode bench render`.
#[derive(clap::Args, Debug)]
pub struct BenchRenderArgs {
    /// Splats in the scene (a sphere that fills the frame).
    #[arg(long, default_value_t = 1_000_000)]
    pub splats: usize,
    /// Image width.
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Timed frames per renderer (after one warm-up frame).
    #[arg(long, default_value_t = 5)]
    pub frames: usize,
    /// Renderers to time (default: every registered one).
    #[arg(long, value_delimiter = ',')]
    pub renderers: Vec<String>,
}

/// Renders the benchmark scene with each renderer and prints frame time and splats/s
/// (best of `frames`, with the mean), naming the GPU adapter used.
pub fn run(args: &BenchRenderArgs, registry: &Registry) -> anyhow::Result<()> {
    if args.splats == 0 || args.frames == 0 {
        anyhow::bail!("--splats and --frames must be positive");
    }
    let (splats, camera) = spherode_render::scenes::bench_scene(args.splats, args.width, args.height);
    let lighting = Lighting::default();
    let names = if args.renderers.is_empty() { registry.names::<RendererKind>() } else { args.renderers.clone() };
    let adapter = match spherode_gpu::context() {
        Ok(c) => c.describe(),
        Err(e) => format!("none ({e})"),
    };
    println!("render bench: {} splats at {}x{}, GPU adapter: {adapter}", args.splats, args.width, args.height);
    for name in names {
        let spec = StageSpec::named(&name);
        let mut renderer = match registry.create::<RendererKind>(&spec.kind, &spec.params) {
            Ok(r) => r,
            Err(Error::Gpu(msg)) => {
                println!("{name:>16}: skipped ({msg})");
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        renderer.render(&splats, &camera, &lighting)?; // warm-up: pipelines, targets, buffers
        let mut times = Vec::with_capacity(args.frames);
        for _ in 0..args.frames {
            let t = Instant::now();
            renderer.render(&splats, &camera, &lighting)?;
            times.push(t.elapsed().as_secs_f64());
        }
        let best = times.iter().copied().fold(f64::INFINITY, f64::min);
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        println!(
            "{name:>16}: {:8.1} ms/frame (mean {:.1}), {:8.2} M splats/s",
            best * 1e3,
            mean * 1e3,
            args.splats as f64 / best / 1e6
        );
    }
    Ok(())
}
