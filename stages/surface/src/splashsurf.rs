//! The built-in reconstructor `splashsurf`: marching cubes over the SPH colour field, by
//! [`splashsurf_lib`] (the SPlisHSPlasH group's library), with optional clean-up, smoothing
//! and normal smoothing afterwards.
//!
//! Every length is in units of the particle spacing, so one set of params fits every scene
//! resolution.

use crate::SurfaceReconstructor;
use glam::Vec3;
use spherode_core::error::chain_message as chain;
use spherode_core::registry::StageKind;
use spherode_core::{Error, Mesh, Result};
use splashsurf_lib::nalgebra::Vector3;
use splashsurf_lib::postprocessing;
use splashsurf_lib::{Parameters, SurfaceReconstruction};

/// Params of `splashsurf`. Lengths are multiples of the particle spacing.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SplashsurfParams {
    /// Particle radius over the spacing. splashsurf gives each particle the volume (2r)³, so
    /// 0.5 makes it one lattice cell and the colour field reads 1 inside fluid at rest.
    pub particle_radius: f32,
    /// Smoothing length over the spacing; the kernel reaches zero at twice this (splashsurf's
    /// convention), so 1.0 is the solver's own support of 2 spacings.
    pub smoothing_length: f32,
    /// Marching-cubes cell edge over the spacing: smaller is smoother and slower (cost grows
    /// as its inverse cube).
    pub cube_size: f32,
    /// Iso value of the colour field (density over rest density) where the surface lies;
    /// lower is fatter, below 0.5 it bridges gaps between separate drops.
    pub iso_value: f32,
    /// Snap marching-cubes vertices that lie close to one grid point into one (Moore and
    /// Warren's mesh displacement) and merge the "barnacle" triangle fans: about a third of
    /// the triangles, and no slivers.
    pub decimate: bool,
    /// Taubin smoothing passes (λ = 0.5, μ = −0.53): removes the particle-scale ripple
    /// without the shrinking plain Laplacian smoothing causes. 0 keeps the raw iso-surface.
    pub smoothing_iterations: u32,
    /// Laplacian passes over the vertex normals (area-weighted face normals), for shading
    /// that hides the triangles. 0 keeps them as they are.
    pub normal_smoothing_iterations: u32,
}

impl Default for SplashsurfParams {
    fn default() -> Self {
        SplashsurfParams {
            particle_radius: 0.5,
            smoothing_length: 1.0,
            cube_size: 0.5,
            iso_value: 0.6,
            decimate: true,
            smoothing_iterations: 10,
            normal_smoothing_iterations: 5,
        }
    }
}

impl SplashsurfParams {
    /// Refuses values that cannot give a surface, naming the param.
    pub fn check(&self) -> Result<()> {
        let positive = [
            ("particle_radius", self.particle_radius),
            ("smoothing_length", self.smoothing_length),
            ("cube_size", self.cube_size),
            ("iso_value", self.iso_value),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(format!("{name} must be positive, got {v}")));
            }
        }
        if self.cube_size > 4.0 * self.smoothing_length {
            return Err(bad(format!(
                "cube_size {} is coarser than the kernel ({} spacings across); use at most 4 × smoothing_length",
                self.cube_size,
                2.0 * self.smoothing_length
            )));
        }
        Ok(())
    }
}

fn bad(message: String) -> Error {
    Error::StageParams {
        kind: <crate::SurfaceKind as StageKind>::KIND.into(),
        name: "splashsurf".into(),
        message,
    }
}

/// The `splashsurf` reconstructor; keeps splashsurf's buffers between frames.
#[derive(Default)]
pub struct Splashsurf {
    /// Its params.
    pub params: SplashsurfParams,
    workspace: SurfaceReconstruction<i64, f32>,
}

impl std::fmt::Debug for Splashsurf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Splashsurf")
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

impl Splashsurf {
    /// A reconstructor with `params` (checked).
    pub fn new(params: SplashsurfParams) -> Result<Self> {
        params.check()?;
        Ok(Splashsurf {
            params,
            workspace: SurfaceReconstruction::default(),
        })
    }

    /// splashsurf's own parameters for particles `spacing` apart (absolute lengths).
    pub fn parameters(&self, spacing: f32) -> Parameters<f32> {
        let p = &self.params;
        let r = p.particle_radius * spacing;
        let mut out = Parameters::new(r, 2.0 * p.smoothing_length * spacing, p.cube_size * spacing);
        out.iso_surface_threshold = p.iso_value;
        out
    }
}

impl SurfaceReconstructor for Splashsurf {
    fn name(&self) -> &str {
        "splashsurf"
    }

    fn reconstruct(&mut self, positions: &[Vec3], spacing: f32) -> Result<Mesh> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(Error::Input(format!(
                "surface: the particle spacing must be positive, got {spacing}"
            )));
        }
        if positions.is_empty() {
            return Ok(Mesh {
                normals: Some(Vec::new()),
                ..Mesh::default()
            });
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::Input(format!(
                "surface: particle {i} is not finite ({})",
                positions[i]
            )));
        }
        let points: Vec<Vector3<f32>> = positions
            .iter()
            .map(|p| Vector3::new(p.x, p.y, p.z))
            .collect();
        let parameters = self.parameters(spacing);
        splashsurf_lib::reconstruct_surface_inplace(&points, &parameters, &mut self.workspace)
            .map_err(|e| Error::Input(format!("surface reconstruction failed: {}", chain(&e))))?;
        let mut mesh = std::mem::take(&mut self.workspace.mesh);
        let p = self.params;
        let mut connectivity = None;
        if p.decimate && !mesh.triangles.is_empty() {
            postprocessing::marching_cubes_cleanup(&mut mesh, &self.workspace.grid, None, 5, false);
            connectivity = Some(postprocessing::decimation(&mut mesh, false));
        }
        let needs_connectivity = p.smoothing_iterations > 0 || p.normal_smoothing_iterations > 0;
        if needs_connectivity && connectivity.is_none() {
            use splashsurf_lib::mesh::Mesh3d;
            connectivity = Some(mesh.vertex_vertex_connectivity());
        }
        let weights = vec![1.0f32; mesh.vertices.len()];
        if let Some(c) = connectivity.as_ref().filter(|_| p.smoothing_iterations > 0) {
            // Taubin's λ|μ: a shrinking pass then an inflating one, so the low frequencies
            // (the shape, its volume) stay and the particle-scale ripple goes.
            for _ in 0..p.smoothing_iterations {
                postprocessing::par_laplacian_smoothing_inplace(&mut mesh, c, 1, 0.5, &weights);
                postprocessing::par_laplacian_smoothing_inplace(&mut mesh, c, 1, -0.53, &weights);
            }
        }
        let mut normals: Vec<Vector3<f32>> = mesh
            .par_vertex_normals()
            .into_iter()
            .map(|n| n.into_inner())
            .collect();
        if let Some(c) = connectivity
            .as_ref()
            .filter(|_| p.normal_smoothing_iterations > 0)
        {
            postprocessing::par_laplacian_smoothing_normals_inplace(
                &mut normals,
                c,
                p.normal_smoothing_iterations as usize,
            );
        }
        let out = Mesh {
            positions: mesh
                .vertices
                .iter()
                .map(|v| Vec3::new(v.x, v.y, v.z))
                .collect(),
            triangles: mesh.triangles.iter().map(|t| t.map(|i| i as u32)).collect(),
            normals: Some(
                normals
                    .iter()
                    .map(|n| Vec3::new(n.x, n.y, n.z).normalize_or_zero())
                    .collect(),
            ),
            colors: None,
            source: None,
            skipped_degenerate: 0,
        };
        // Hand the buffers back for the next frame.
        self.workspace.mesh = mesh;
        Ok(out)
    }
}
