//! `--max-memory` and `--max-particles`: how big a request `run`, `validate` and `sample` may
//! make, decided from the estimate before anything is allocated.

use crate::sample_pipeline;
use spherode_core::{Pipeline, Registry};
use spherode_run::size::{self, Limits, SizeEstimate};

/// The limit flags shared by `run`, `validate` and `sample`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct LimitArgs {
    /// Refuse a request whose estimated memory is past BYTES (default: half of this
    /// machine's memory, from /proc/meminfo).
    #[arg(long, value_name = "BYTES")]
    pub max_memory: Option<u64>,
    /// Refuse a request of more than N particles (or sampled points).
    #[arg(long, value_name = "N")]
    pub max_particles: Option<u64>,
}

impl LimitArgs {
    /// The limits these flags ask for.
    pub fn limits(&self) -> Limits {
        Limits::new(self.max_memory, self.max_particles)
    }
}

/// The cloud a sample-only pipeline will make: its sampler's name, its request, and the
/// estimate (`None` for a pipeline that simulates). The one place both the size warnings and
/// the limits look a sample section up.
pub fn sample_estimate(
    p: &Pipeline,
    reg: &Registry,
) -> anyhow::Result<Option<(String, spherode_core::stages::SampleRequest, SizeEstimate)>> {
    if !sample_pipeline::is_sample_only(p) {
        return Ok(None);
    }
    let job = sample_pipeline::sample_job(p, reg)?;
    let kind = p
        .sample
        .as_ref()
        .expect("a sample-only pipeline samples")
        .sampler
        .kind
        .clone();
    let estimate = size::cloud_estimate(&job.mesh, &kind, &job.request);
    Ok(Some((kind, job.request, estimate)))
}

/// What `p` will make (its sample section's cloud, or its scene's particles), what to blame
/// and the hint: worked out from the pipeline and its meshes only.
pub fn pipeline_estimate(
    p: &Pipeline,
    reg: &Registry,
) -> anyhow::Result<(SizeEstimate, String, &'static str)> {
    if let Some((kind, request, estimate)) = sample_estimate(p, reg)? {
        let (what, hint) = match request.spacing {
            Some(d) if kind == "volume" => (format!("sample.spacing = {d}"), size::SPACING_HINT),
            _ => (
                format!("sample.count = {}", request.count),
                size::COUNT_HINT,
            ),
        };
        Ok((estimate, what, hint))
    } else {
        let estimate = size::scene_estimate(p)?;
        Ok((
            estimate,
            format!(
                "the scene (scene.spacing = {}, scene.domain = {:?}..{:?})",
                p.scene.spacing,
                p.scene.domain.min.to_array(),
                p.scene.domain.max.to_array()
            ),
            size::SPACING_HINT,
        ))
    }
}

/// Refuses `p` past `limits`, else returns its estimate.
pub fn check_pipeline(
    p: &Pipeline,
    reg: &Registry,
    limits: &Limits,
) -> anyhow::Result<SizeEstimate> {
    let (estimate, what, hint) = pipeline_estimate(p, reg)?;
    limits.check(&estimate, &what, hint)?;
    Ok(estimate)
}
