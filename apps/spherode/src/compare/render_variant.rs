//! A renderer variant: speed, and how far its image is from the first variant's.

use super::sim_variant::median;
use super::{CompareArgs, Measured, VariantResult};
use crate::sample_pipeline::sample_job;
use spherode_core::registry::RendererKind;
use spherode_core::{Frame, Image, Pipeline, Registry, SplatCloud};
use spherode_run::initial_world;
use std::time::Instant;

/// What a renderer variant measured.
#[derive(Debug, Clone)]
pub struct RenderResult {
    /// Splats drawn.
    pub splats: usize,
    /// Median milliseconds per image.
    pub ms: f64,
    /// Splats per second.
    pub splats_per_s: f64,
    /// Mean absolute difference from the first variant's image, per channel, 0..1.
    pub mean_difference: f64,
    /// Fraction of pixels that differ from the first variant's by more than 10 %.
    pub differing_pixels: f64,
}

/// Renders the pipeline's first frame (or its sampled cloud) with the variant's renderer.
pub fn measure(
    p: &Pipeline,
    reg: &Registry,
    label: &str,
    args: &CompareArgs,
    first: Option<&VariantResult>,
) -> anyhow::Result<Option<VariantResult>> {
    let settings = p.render.as_ref().expect("checked by the caller");
    let (splats, bounds) = scene_splats(p, reg)?;
    // No silent fallback here: comparing cpu_splat with itself would be a lie.
    let mut renderer =
        reg.create::<RendererKind>(&settings.renderer.kind, &settings.renderer.params)?;
    let camera = spherode_render::camera_for(settings, &bounds);
    let mut times = Vec::new();
    let mut image = None;
    for _ in 0..args.repeat.max(1) {
        let t0 = Instant::now();
        let img = renderer.render(&splats, &camera, &settings.lighting)?;
        times.push(t0.elapsed().as_secs_f64());
        image = Some(img);
    }
    let image = image.expect("at least one repeat");
    let ms = 1e3 * median(times.into_iter());
    let (mean_difference, differing_pixels) = match first.and_then(|f| f.image.as_ref()) {
        Some(reference) => difference(reference, &image),
        None => (0.0, 0.0),
    };
    Ok(Some(VariantResult {
        label: label.to_string(),
        image: Some(image),
        measured: Measured::Render(RenderResult {
            splats: splats.len(),
            ms,
            splats_per_s: splats.len() as f64 / (ms * 1e-3).max(1e-12),
            mean_difference,
            differing_pixels,
        }),
    }))
}

fn scene_splats(p: &Pipeline, reg: &Registry) -> anyhow::Result<(SplatCloud, spherode_core::Aabb)> {
    let settings = p.render.as_ref().expect("checked by the caller");
    if p.sample.is_some() {
        let job = sample_job(p, reg)?;
        let cloud = job.sampler.sample(&job.mesh, &job.request)?.cloud;
        let bounds = cloud.bounds();
        return Ok((spherode_render::splats_from_cloud(&cloud, None), bounds));
    }
    let world = initial_world(&spherode_sph::SphSetup::resolve(p, reg)?)?;
    let frame = Frame {
        index: 0,
        time: 0.0,
        steps: 0,
        particles: &world.particles,
        spacing: p.scene.spacing,
    };
    let eye = spherode_render::camera_for(settings, &p.scene.domain).eye;
    Ok((
        spherode_render::splats_from_frame_facing(&frame, settings, eye),
        p.scene.domain,
    ))
}

/// Mean absolute channel difference (0..1) and the fraction of pixels off by more than 10 %.
pub fn difference(a: &Image, b: &Image) -> (f64, f64) {
    if a.width != b.width || a.height != b.height {
        return (1.0, 1.0);
    }
    let mut sum = 0u64;
    let mut off = 0usize;
    for (pa, pb) in a.rgba.chunks_exact(4).zip(b.rgba.chunks_exact(4)) {
        let d: Vec<u32> = (0..3)
            .map(|k| (pa[k] as i32 - pb[k] as i32).unsigned_abs())
            .collect();
        sum += d.iter().map(|&x| x as u64).sum::<u64>();
        if d.iter().any(|&x| x > 25) {
            off += 1;
        }
    }
    let pixels = (a.width as usize * a.height as usize).max(1);
    (
        sum as f64 / (pixels as f64 * 3.0 * 255.0),
        off as f64 / pixels as f64,
    )
}
