//! The particle and grid buffers on the device, and copying them back.

use super::dfsph::DfsphBuffers;
use super::erosion::ErosionBuffers;
use crate::{checked, wait_idle, GpuContext};
use spherode_core::{Error, Result, World};
use wgpu::util::DeviceExt;

/// Every storage buffer the SPH passes use.
pub struct Buffers {
    /// xyz position, w mass (ψ = ρ0·V_b for static particles).
    pub pos: wgpu::Buffer,
    /// xyz velocity.
    pub vel: wgpu::Buffer,
    /// Phase code per particle.
    pub phase: wgpu::Buffer,
    /// xyz normal (static: for renderers drawing from these buffers).
    pub normal: wgpu::Buffer,
    /// Density and pressure.
    pub rho_p: wgpu::Buffer,
    /// xyz acceleration.
    pub acc: wgpu::Buffer,
    /// Velocity Verlet: the start-of-step accelerations (a stub of 16 bytes otherwise).
    pub acc0: wgpu::Buffer,
    /// XSPH: each fluid particle's position correction per second (a stub otherwise).
    pub shift: wgpu::Buffer,
    /// Particles per cell.
    pub cell_count: wgpu::Buffer,
    /// First sorted slot of each cell.
    pub cell_start: wgpu::Buffer,
    /// Each particle's cell.
    pub cell_of: wgpu::Buffer,
    /// Each particle's rank within its cell.
    pub rank: wgpu::Buffer,
    /// Particle indices by cell, in the order the count pass's atomics ranked them.
    pub scattered: wgpu::Buffer,
    /// Particle indices sorted by cell, each cell's in index order.
    pub sorted: wgpu::Buffer,
    /// Per-block totals of the cell-count scan.
    pub block_sums: wgpu::Buffer,
    /// Pressure against density, sampled from the pipeline's equation of state.
    pub eos_table: wgpu::Buffer,
    /// The step's figures per workgroup of 256 particles (`reduce.wgsl`).
    pub partials: wgpu::Buffer,
    /// The step's figures (`reduce_final.wgsl`), and the mappable copy read back each step.
    pub figures: wgpu::Buffer,
    /// Host-readable copy of `figures`.
    pub figures_staging: wgpu::Buffer,
    /// DFSPH's arrays, when the pipeline's pressure solver is `dfsph`.
    pub dfsph: Option<DfsphBuffers>,
    /// Erosion's arrays, when the pipeline erodes.
    pub erosion: Option<ErosionBuffers>,
}

/// Usage of every storage buffer: bound to passes, cleared, uploaded to and read back.
pub(super) const STORAGE: wgpu::BufferUsages = wgpu::BufferUsages::STORAGE
    .union(wgpu::BufferUsages::COPY_DST)
    .union(wgpu::BufferUsages::COPY_SRC);

impl Buffers {
    /// Uploads the world; static particles carry their Akinci mass ψ = ρ0·V_b in `pos.w`.
    /// `verlet`, `xsph`, `dfsph` and `erosion` say whether the start-of-step accelerations,
    /// the XSPH corrections, DFSPH's and erosion's arrays need room for every particle.
    pub fn upload(
        ctx: &GpuContext,
        world: &World,
        cells: usize,
        eos_table: &[f32],
        (verlet, xsph, dfsph, erosion): (bool, bool, bool, bool),
    ) -> Result<Buffers> {
        let p = &world.particles;
        let n = p.len();
        let pos: Vec<[f32; 4]> = (0..n)
            .map(|i| {
                let m = if p.phase[i].is_dynamic() {
                    p.mass[i]
                } else {
                    p.psi[i]
                };
                let x = p.position[i];
                [x.x, x.y, x.z, m]
            })
            .collect();
        let vel: Vec<[f32; 4]> = p.velocity.iter().map(|v| [v.x, v.y, v.z, 0.0]).collect();
        let phase: Vec<u32> = p.phase.iter().map(|ph| ph.code() as u32).collect();
        let normal: Vec<[f32; 4]> = p.normal.iter().map(|v| [v.x, v.y, v.z, 0.0]).collect();
        let blocks = cells.div_ceil(256).max(1);
        let dfsph = if dfsph {
            Some(DfsphBuffers::new(ctx, n)?)
        } else {
            None
        };
        let erosion = if erosion {
            Some(ErosionBuffers::upload(ctx, world)?)
        } else {
            None
        };
        checked(ctx, "SPH buffers", |d| {
            let init = |label: &str, bytes: &[u8]| {
                d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytes,
                    usage: STORAGE,
                })
            };
            let zeroed = |label: &str, size: usize| zeroed(d, label, size);
            Buffers {
                pos: init("pos", bytemuck::cast_slice(&pos)),
                vel: init("vel", bytemuck::cast_slice(&vel)),
                phase: init("phase", bytemuck::cast_slice(&phase)),
                normal: init("normal", bytemuck::cast_slice(&normal)),
                rho_p: zeroed("rho_p", n * 8),
                acc: zeroed("acc", n * 16),
                acc0: zeroed("acc0", if verlet { n * 16 } else { 16 }),
                shift: zeroed("xsph shift", if xsph { n * 16 } else { 16 }),
                cell_count: zeroed("cell_count", cells * 4),
                cell_start: zeroed("cell_start", cells * 4),
                cell_of: zeroed("cell_of", n * 4),
                rank: zeroed("rank", n * 4),
                scattered: zeroed("scattered", n * 4),
                sorted: zeroed("sorted", n * 4),
                block_sums: zeroed("block_sums", blocks * 4),
                eos_table: init("eos_table", bytemuck::cast_slice(eos_table)),
                partials: zeroed("step partials", n.div_ceil(256).max(1) * 16),
                figures: zeroed("step figures", 16),
                figures_staging: readable(d, "step figures (read back)", 16),
                dfsph,
                erosion,
            }
        })
    }
}

/// A zeroed storage buffer of `size` bytes (at least 16, so an unused array still binds).
pub(super) fn zeroed(d: &wgpu::Device, label: &str, size: usize) -> wgpu::Buffer {
    d.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16) as u64,
        usage: STORAGE,
        mapped_at_creation: false,
    })
}

/// A host-readable buffer of `size` bytes that a step's figures are copied into.
pub(super) fn readable(d: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    d.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    })
}

/// Copies `buffers` back to the host in one submission and one wait.
pub fn download(ctx: &GpuContext, buffers: &[&wgpu::Buffer]) -> Result<Vec<Vec<u8>>> {
    let staging = checked(ctx, "staging buffers", |d| {
        buffers
            .iter()
            .map(|b| {
                d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("sph staging"),
                    size: b.size(),
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                })
            })
            .collect::<Vec<_>>()
    })?;
    checked(ctx, "buffer copy", |d| {
        let mut enc = d.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: None });
        for (b, s) in buffers.iter().zip(&staging) {
            enc.copy_buffer_to_buffer(b, 0, s, 0, b.size());
        }
        ctx.queue.submit([enc.finish()]);
    })?;
    read_mapped(ctx, &staging.iter().collect::<Vec<_>>(), "SPH readback")
}

/// Maps every buffer of `staging` (all `MAP_READ`), waits once for the device, and returns
/// their bytes; `what` names the read in errors.
pub fn read_mapped(
    ctx: &GpuContext,
    staging: &[&wgpu::Buffer],
    what: &str,
) -> Result<Vec<Vec<u8>>> {
    let (tx, rx) = std::sync::mpsc::channel();
    for b in staging {
        let tx = tx.clone();
        b.map_async(wgpu::MapMode::Read, .., move |r| {
            let _ = tx.send(r);
        });
    }
    drop(tx);
    wait_idle(ctx)?;
    for _ in staging {
        rx.recv()
            .map_err(|_| Error::Gpu(format!("{what}: map callback never ran")))?
            .map_err(|e| Error::Gpu(format!("{what}: mapping failed: {e}")))?;
    }
    let mut out = Vec::with_capacity(staging.len());
    for b in staging {
        let bytes = b
            .get_mapped_range(..)
            .map_err(|e| Error::Gpu(format!("{what}: {e}")))?
            .to_vec();
        b.unmap();
        out.push(bytes);
    }
    Ok(out)
}

/// What the device measured at the end of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepFigures {
    /// The fastest moving particle's speed (m/s), among those the guard lets pass.
    pub max_speed: f32,
    /// Mean |ρ − ρ0| / ρ0 over fluid particles.
    pub density_error: f32,
    /// The first particle the blow-up guard would stop at, if any.
    pub bad: Option<usize>,
}

impl StepFigures {
    /// The figures from the 16 bytes `reduce_final.wgsl` wrote: the largest squared speed
    /// and the summed density error (f32 bits), the fluid count, the first flagged particle.
    pub fn from_bytes(bytes: &[u8]) -> Result<StepFigures> {
        let words: [u32; 4] = bytemuck::try_pod_read_unaligned(bytes.get(..16).unwrap_or(&[]))
            .map_err(|e| Error::Gpu(format!("step figures: {e}")))?;
        let fluid = words[2].max(1) as f32;
        Ok(StepFigures {
            max_speed: f32::from_bits(words[0]).sqrt(),
            density_error: f32::from_bits(words[1]) / fluid,
            bad: (words[3] != u32::MAX).then_some(words[3] as usize),
        })
    }
}
