//! The solver's particle arrays as it lends them to a renderer on the same device, so a
//! live view draws the simulation where it runs instead of copying every particle to the
//! host for every frame.

use super::buffers::download;
use crate::GpuContext;
use spherode_core::{Error, Particles, Result, Vec3A};

/// Handles on the wgpu solver's particle buffers (wgpu buffers are shared handles: cloning
/// one copies no data). The layout is the solver's: `pos` xyz + mass, `vel` xyz + 0, `phase`
/// one `u32` phase code, `rho_p` density and pressure, `normal` xyz + 0 (the world's
/// normals at upload: static, since nothing on the device moves a wall or a solid).
#[derive(Debug, Clone)]
pub struct DeviceParticles {
    /// xyz position, w mass (`array<vec4<f32>>`).
    pub pos: wgpu::Buffer,
    /// xyz velocity (`array<vec4<f32>>`).
    pub vel: wgpu::Buffer,
    /// Phase codes (`array<u32>`).
    pub phase: wgpu::Buffer,
    /// Density and pressure (`array<vec2<f32>>`).
    pub rho_p: wgpu::Buffer,
    /// Normals of walls and solids (`array<vec4<f32>>`).
    pub normal: wgpu::Buffer,
    /// Particles in every buffer.
    pub count: u32,
    /// The solver's rest density (walls and solids read it back as their density).
    pub rest_density: f32,
}

impl DeviceParticles {
    /// Copies the moving state back into `p`, which must be the world these buffers were
    /// uploaded from (its phases and normals are kept): for a renderer that only draws on
    /// the host.
    pub fn download_into(&self, ctx: &GpuContext, p: &mut Particles) -> Result<()> {
        if p.len() != self.count as usize {
            return Err(Error::Gpu(format!(
                "device particles: {} on the device, {} on the host",
                self.count,
                p.len()
            )));
        }
        // One copy, one submission and one wait for the three arrays.
        let bytes = download(ctx, &[&self.pos, &self.vel, &self.rho_p])?;
        let pos: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes[0]);
        let vel: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes[1]);
        let rho_p: Vec<[f32; 2]> = bytemuck::pod_collect_to_vec(&bytes[2]);
        for i in 0..p.len() {
            p.position[i] = Vec3A::new(pos[i][0], pos[i][1], pos[i][2]);
            p.velocity[i] = Vec3A::new(vel[i][0], vel[i][1], vel[i][2]);
            if p.phase[i].is_dynamic() {
                p.density[i] = rho_p[i][0];
                p.pressure[i] = rho_p[i][1];
            } else {
                p.density[i] = self.rest_density;
            }
        }
        Ok(())
    }
}
