//! `spherode bench render`: splats per second for every renderer on the same scene.

use crate::out::outln;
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
    /// Print one JSON object on stdout (scene, adapter and a row per renderer) instead of
    /// the lines.
    #[arg(long)]
    pub json: bool,
}

/// CPU seconds used by this process so far (all threads, user + system), from
/// `/proc/self/stat` on Linux; on a shared machine this shows the work a frame costs when
/// the wall-clock time is inflated by other load. `None` elsewhere.
fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0) // USER_HZ is 100 on every Linux spherode runs on
}

/// Renders the benchmark scene with each renderer and prints frame time and splats/s
/// (best of `frames`, with the mean and CPU time per frame), naming the GPU adapter used.
pub fn run(args: &BenchRenderArgs, registry: &Registry) -> anyhow::Result<()> {
    if args.splats == 0 || args.frames == 0 {
        anyhow::bail!("--splats and --frames must be positive");
    }
    let (splats, camera) =
        spherode_render::scenes::bench_scene(args.splats, args.width, args.height);
    let lighting = Lighting::default();
    let names = if args.renderers.is_empty() {
        registry.names::<RendererKind>()
    } else {
        args.renderers.clone()
    };
    let adapter = match spherode_gpu::context() {
        Ok(c) => c.describe(),
        Err(e) => format!("none ({e})"),
    };
    if !args.json {
        outln!(
            "render bench: {} splats at {}x{}, GPU adapter: {adapter}",
            args.splats,
            args.width,
            args.height
        )?;
    }
    let mut rows = Vec::new();
    for name in names {
        let spec = StageSpec::named(&name);
        let mut renderer = match registry.create::<RendererKind>(&spec.kind, &spec.params) {
            Ok(r) => r,
            Err(Error::Gpu(msg)) => {
                if args.json {
                    rows.push(serde_json::json!({"renderer": name, "skipped": msg}));
                } else {
                    outln!("{name:>16}: skipped ({msg})")?;
                }
                continue;
            }
            Err(e) => return Err(e.into()),
        };
        renderer.render(&splats, &camera, &lighting)?; // warm-up: pipelines, targets, buffers
        let mut times = Vec::with_capacity(args.frames);
        let cpu_start = process_cpu_seconds();
        for _ in 0..args.frames {
            let t = Instant::now();
            renderer.render(&splats, &camera, &lighting)?;
            times.push(t.elapsed().as_secs_f64());
        }
        let cpu = cpu_start
            .zip(process_cpu_seconds())
            .map(|(a, b)| (b - a) / args.frames as f64);
        let best = times.iter().copied().fold(f64::INFINITY, f64::min);
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        if args.json {
            rows.push(serde_json::json!({
                "renderer": name,
                "ms_per_frame": best * 1e3,
                "mean_ms_per_frame": mean * 1e3,
                "cpu_ms_per_frame": cpu.map(|c| c * 1e3),
                "m_splats_per_second": args.splats as f64 / best / 1e6,
            }));
            continue;
        }
        let cpu_note = cpu
            .map(|c| format!(", {:.0} ms CPU/frame", c * 1e3))
            .unwrap_or_default();
        outln!(
            "{name:>16}: {:8.1} ms/frame (mean {:.1}{cpu_note}), {:8.2} M splats/s",
            best * 1e3,
            mean * 1e3,
            args.splats as f64 / best / 1e6
        )?;
    }
    if args.json {
        let v = serde_json::json!({
            "bench": "render",
            "splats": args.splats,
            "width": args.width,
            "height": args.height,
            "adapter": adapter,
            "renderers": rows,
        });
        outln!("{v}")?;
    }
    Ok(())
}
