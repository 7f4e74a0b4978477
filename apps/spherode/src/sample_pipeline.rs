//! Pipelines that only sample a mesh: `cloud.ply`, and a picture when there is a `render`
//! section.

use spherode_core::atomic_file::write_bytes_atomic;
use spherode_core::pipeline::RenderSettings;
use spherode_core::registry::SamplerKind;
use spherode_core::{Image, Mesh, Pipeline, PointCloud, Registry, SampleRequest, Sampler};
use std::path::Path;
use std::time::Instant;

/// True when the pipeline samples a mesh and simulates nothing.
pub fn is_sample_only(p: &Pipeline) -> bool {
    p.sample.is_some() && p.scene.fluid.is_empty() && p.scene.solids.is_empty()
}

/// A pipeline's `sample` section made ready to run: its mesh, its sampler and the request.
pub struct SampleJob {
    /// The loaded mesh.
    pub mesh: Mesh,
    /// The sampler the section names.
    pub sampler: Box<dyn Sampler>,
    /// Count, spacing, seed and normals from the section.
    pub request: SampleRequest,
}

/// Loads the mesh and creates the sampler of `p.sample` (which must be set); `run` and
/// `compare` share it so both sample exactly the same way.
pub fn sample_job(p: &Pipeline, reg: &Registry) -> anyhow::Result<SampleJob> {
    let s = p.sample.as_ref().expect("callers check the sample section");
    Ok(SampleJob {
        mesh: spherode_sampling::load_obj(&s.mesh)?,
        sampler: reg.create::<SamplerKind>(&s.sampler.kind, &s.sampler.params)?,
        request: SampleRequest {
            count: s.count,
            spacing: s.spacing,
            seed: p.seed,
            normals: s.normals,
        },
    })
}

/// Renders a point cloud as `settings` asks, with the camera fitted to the cloud; returns the
/// image and the fallback warning, if the renderer fell back.
pub fn render_cloud(
    reg: &Registry,
    settings: &RenderSettings,
    cloud: &PointCloud,
) -> anyhow::Result<(Image, Option<String>)> {
    let (mut r, warning) = spherode_render::renderer_with_fallback(reg, &settings.renderer)?;
    let splats = spherode_render::splats_from_cloud(cloud, None);
    let camera = spherode_render::camera_for(settings, &cloud.bounds());
    Ok((r.render(&splats, &camera, &settings.lighting)?, warning))
}

/// Samples, writes `cloud.ply` (and `frames/frame_00000.png`), and a `summary.json`, which it
/// returns.
pub fn run(
    p: &Pipeline,
    reg: &Registry,
    out: &Path,
    quiet: bool,
) -> anyhow::Result<serde_json::Value> {
    let s = p.sample.as_ref().expect("checked by is_sample_only");
    let SampleJob {
        mesh,
        sampler,
        request,
    } = sample_job(p, reg)?;
    let t0 = Instant::now();
    let sampled = sampler.sample(&mesh, &request)?;
    let secs = t0.elapsed().as_secs_f64();
    let cloud = &sampled.cloud;
    spherode_export::write_cloud_ply(&out.join("cloud.ply"), cloud, p.export.ascii)?;
    if let Some(settings) = &p.render {
        let (image, warning) = render_cloud(reg, settings, cloud)?;
        if let Some(w) = warning {
            eprintln!("warning: {w}");
        }
        spherode_render::write_png(&out.join("frames").join("frame_00000.png"), &image)?;
    }
    let summary = serde_json::json!({
        "name": p.name,
        "mesh": s.mesh,
        "sampler": s.sampler.kind,
        "points": cloud.len(),
        "triangles": mesh.triangles.len(),
        "triangles_used": sampled.report.triangles_used,
        "skipped_degenerate": sampled.report.skipped,
        "min_distance": sampled.report.min_distance,
        "seconds": secs,
        "points_per_second": cloud.len() as f64 / secs.max(1e-12),
    });
    write_bytes_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&summary)?.as_bytes(),
    )?;
    if !quiet {
        eprintln!(
            "{}: {} points from {} triangles ({} used, {} skipped) with {} in {:.3} s; wrote {}",
            s.mesh.display(),
            cloud.len(),
            mesh.triangles.len(),
            sampled.report.triangles_used,
            sampled.report.skipped,
            s.sampler.kind,
            secs,
            out.join("cloud.ply").display()
        );
    }
    Ok(summary)
}
