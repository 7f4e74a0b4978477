//! The solver's particle arrays as it lends them to a renderer on the same device, so a
//! live view draws the simulation where it runs instead of copying every particle to the
//! host for every frame.

use super::buffers::download;
use crate::GpuContext;
use spherode_core::{Error, Particles, Phase, Result, Vec3A};

/// Handles on the wgpu solver's particle buffers (wgpu buffers are shared handles: cloning
/// one copies no data). The layout is the solver's: `pos` xyz + mass, `vel` xyz + 0, `phase`
/// one `u32` phase code, `rho_p` density and pressure, `normal` xyz + 0 (the world's
/// normals at upload: static, since nothing on the device moves a wall or a solid). Where
/// the pipeline erodes, phases change on the device and `erosion_state` holds each
/// particle's mass, sediment, ψ target and depth.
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
    /// Erosion's per-particle (mass, sediment, ψ target, depth), when the pipeline erodes
    /// (`array<vec4<f32>>`).
    pub erosion_state: Option<wgpu::Buffer>,
    /// Particles in every buffer.
    pub count: u32,
    /// The solver's rest density (walls and solids read it back as their density).
    pub rest_density: f32,
}

impl DeviceParticles {
    /// Copies the moving state back into `p`, which must be the world these buffers were
    /// uploaded from (its normals are kept; its phases too, unless the pipeline erodes, when
    /// phases, masses, sediment, ψ and depths come back as well): for a renderer that only
    /// draws on the host.
    pub fn download_into(&self, ctx: &GpuContext, p: &mut Particles) -> Result<()> {
        if p.len() != self.count as usize {
            return Err(Error::Gpu(format!(
                "device particles: {} on the device, {} on the host",
                self.count,
                p.len()
            )));
        }
        // One copy, one submission and one wait for every array.
        let mut buffers = vec![&self.pos, &self.vel, &self.rho_p];
        if let Some(state) = &self.erosion_state {
            buffers.extend([&self.phase, state]);
        }
        let bytes = download(ctx, &buffers)?;
        let pos: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes[0]);
        let vel: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes[1]);
        let rho_p: Vec<[f32; 2]> = bytemuck::pod_collect_to_vec(&bytes[2]);
        if self.erosion_state.is_some() {
            let phase: Vec<u32> = bytemuck::pod_collect_to_vec(&bytes[3]);
            let state: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes[4]);
            eroded_into(p, &pos, &phase, &state)?;
        }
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

/// Brings the host's phases, masses, sediment, ψ (with the targets of walls still relaxing)
/// and depths to the device's, as erosion left them.
fn eroded_into(
    p: &mut Particles,
    pos: &[[f32; 4]],
    phase: &[u32],
    state: &[[f32; 4]],
) -> Result<()> {
    let mut relaxing = false;
    let mut target = vec![0.0; p.len()];
    for i in 0..p.len() {
        let ph = u8::try_from(phase[i])
            .ok()
            .and_then(Phase::from_code)
            .ok_or_else(|| {
                Error::Gpu(format!(
                    "device particles: particle {i} has phase code {}",
                    phase[i]
                ))
            })?;
        let [mass, sediment, goal, depth] = state[i];
        p.phase[i] = ph;
        p.mass[i] = mass;
        p.sediment[i] = sediment;
        if ph.is_dynamic() {
            p.psi[i] = 0.0;
        } else {
            p.psi[i] = pos[i][3];
            target[i] = goal;
            relaxing |= pos[i][3] != goal;
        }
        if let Some(d) = p.depth.get_mut(i) {
            *d = depth;
        }
    }
    p.psi_target = if relaxing { target } else { Vec::new() };
    Ok(())
}
