//! The registered samplers: `seed_linear`, `cdf`, `alias`, `poisson_disk` and `volume`.

use crate::grid::min_distance;
use crate::pickers::{AliasPicker, CdfPicker, LinearPicker};
use crate::poisson::{eliminate, max_radius, EliminationParams};
use crate::surface::{triangles_used, SurfaceTable};
use crate::volume::{fill_volume, VolumeParams};
use spherode_core::{
    Error, Mesh, PointCloud, Result, SampleReport, SampleRequest, Sampled, Sampler,
};

/// How a surface sampler chooses triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PickMethod {
    /// The original linear walk (O(T) per sample), for comparison.
    SeedLinear,
    /// Cumulative areas and binary search.
    Cdf,
    /// Walker/Vose alias table.
    Alias,
}

impl PickMethod {
    /// The registered name.
    pub fn name(self) -> &'static str {
        match self {
            PickMethod::SeedLinear => "seed_linear",
            PickMethod::Cdf => "cdf",
            PickMethod::Alias => "alias",
        }
    }
}

/// Uniform surface sampling; the three variants differ only in triangle choice.
#[derive(Debug, Clone, Copy)]
pub struct SurfaceSampler {
    /// Triangle choice.
    pub method: PickMethod,
}

impl SurfaceSampler {
    /// Samples and also returns the triangle of every point, which tests use to check the
    /// per-triangle distribution.
    pub fn sample_with_triangles(
        &self,
        mesh: &Mesh,
        request: &SampleRequest,
    ) -> Result<(Sampled, Vec<u32>)> {
        let table = SurfaceTable::new(mesh, request.normals)?;
        let (cloud, ids) = draw(&table, self.method, request.count, request.seed, 0);
        let report = SampleReport {
            triangles_used: triangles_used(&ids, table.len()),
            skipped: table.skipped,
            min_distance: None,
        };
        Ok((Sampled { cloud, report }, ids))
    }
}

fn draw(
    table: &SurfaceTable,
    method: PickMethod,
    count: usize,
    seed: u64,
    stream: u64,
) -> (PointCloud, Vec<u32>) {
    match method {
        PickMethod::SeedLinear => {
            table.sample(&LinearPicker::new(&table.areas), count, seed, stream)
        }
        PickMethod::Cdf => table.sample(&CdfPicker::new(&table.areas), count, seed, stream),
        PickMethod::Alias => table.sample(&AliasPicker::new(&table.areas), count, seed, stream),
    }
}

impl Sampler for SurfaceSampler {
    fn name(&self) -> &str {
        self.method.name()
    }

    fn sample(&self, mesh: &Mesh, request: &SampleRequest) -> Result<Sampled> {
        Ok(self.sample_with_triangles(mesh, request)?.0)
    }
}

/// Parameters of `poisson_disk`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PoissonParams {
    /// Candidates drawn per output point before elimination.
    pub oversample: f32,
    /// Weight exponent α.
    pub alpha: f32,
    /// Yuksel's weight limiting.
    pub weight_limiting: bool,
}

impl Default for PoissonParams {
    fn default() -> Self {
        PoissonParams {
            oversample: 5.0,
            alpha: 8.0,
            weight_limiting: true,
        }
    }
}

/// Blue-noise surface samples of an exact count by sample elimination.
#[derive(Debug, Clone, Copy, Default)]
pub struct PoissonDiskSampler {
    /// Settings.
    pub params: PoissonParams,
}

impl Sampler for PoissonDiskSampler {
    fn name(&self) -> &str {
        "poisson_disk"
    }

    fn sample(&self, mesh: &Mesh, request: &SampleRequest) -> Result<Sampled> {
        if !(self.params.oversample >= 1.0 && self.params.oversample <= 100.0) {
            return Err(Error::StageParams {
                kind: "sampler".into(),
                name: "poisson_disk".into(),
                message: format!(
                    "oversample must be in 1..=100, got {}",
                    self.params.oversample
                ),
            });
        }
        let table = SurfaceTable::new(mesh, request.normals)?;
        let n = request.count;
        let candidates = ((n as f64) * self.params.oversample as f64).ceil() as usize;
        let (cloud, ids) = draw(&table, PickMethod::Alias, candidates, request.seed, 1);
        let (keep, min_dist) = eliminate(
            &cloud.positions,
            n,
            table.total_area,
            EliminationParams {
                alpha: self.params.alpha,
                weight_limiting: self.params.weight_limiting,
            },
        );
        let pick = |v: &Vec<glam::Vec3>| keep.iter().map(|&i| v[i as usize]).collect::<Vec<_>>();
        let out = PointCloud {
            positions: pick(&cloud.positions),
            normals: pick(&cloud.normals),
            colors: cloud
                .colors
                .as_ref()
                .map(|c| keep.iter().map(|&i| c[i as usize]).collect()),
        };
        let kept_ids: Vec<u32> = keep.iter().map(|&i| ids[i as usize]).collect();
        let report = SampleReport {
            triangles_used: triangles_used(&kept_ids, table.len()),
            skipped: table.skipped,
            min_distance: min_dist
                .or_else(|| min_distance(&out.positions, max_radius(table.total_area, n))),
        };
        Ok(Sampled { cloud: out, report })
    }
}

/// Parameters of `volume` (in pipelines and on the command line).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VolumeSamplerParams {
    /// Random offset per lattice point as a fraction of the spacing (0: regular lattice).
    pub jitter: f32,
    /// Far-field threshold β of the fast winding number.
    pub beta: f32,
    /// Largest fraction of lattice points allowed an ambiguous winding number.
    pub max_ambiguous: f32,
}

impl Default for VolumeSamplerParams {
    fn default() -> Self {
        let d = VolumeParams::default();
        VolumeSamplerParams {
            jitter: d.jitter,
            beta: d.beta,
            max_ambiguous: d.max_ambiguous,
        }
    }
}

impl From<VolumeSamplerParams> for VolumeParams {
    fn from(p: VolumeSamplerParams) -> Self {
        VolumeParams {
            jitter: p.jitter,
            beta: p.beta,
            max_ambiguous: p.max_ambiguous,
        }
    }
}

/// Interior points of a closed mesh on a lattice at `request.spacing`.
#[derive(Debug, Clone, Copy, Default)]
pub struct VolumeSampler {
    /// Settings.
    pub params: VolumeSamplerParams,
}

impl Sampler for VolumeSampler {
    fn name(&self) -> &str {
        "volume"
    }

    fn sample(&self, mesh: &Mesh, request: &SampleRequest) -> Result<Sampled> {
        let spacing = request.spacing.ok_or_else(|| {
            Error::Input("the volume sampler needs a spacing (--spacing D)".into())
        })?;
        let fill = fill_volume(mesh, spacing, request.seed, &self.params.into())?;
        let report = SampleReport {
            triangles_used: mesh.triangles.len(),
            skipped: mesh.skipped_degenerate,
            min_distance: (self.params.jitter == 0.0).then_some(spacing),
        };
        Ok(Sampled {
            cloud: fill.cloud,
            report,
        })
    }
}
