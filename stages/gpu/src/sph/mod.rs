//! The wgpu compute SPH solver: the same scene and physics as the CPU solver, with the grid
//! built by a counting sort on the device (count, three-pass scan, scatter) and one thread
//! per particle for density, forces and integration.
//!
//! Particle arrays stay on the device between steps; [`Solver::sync`] copies them back when
//! a frame is written, and checks them for blow-ups then.

mod buffers;
mod params;
mod passes;
mod shader;

use buffers::{download, Buffers};
use params::Params;
use passes::Passes;
use shader::KernelSources;
use spherode_core::pipeline::{BoundaryKind, PressureForm};
use spherode_core::registry::EosKind;
use spherode_core::{
    Aabb, Error, PhaseTimes, Pipeline, Registry, Result, Solver, StepStats, Vec3, Vec3A, World,
};
use std::time::Instant;

/// Entries in the equation-of-state table (pressure against density).
const EOS_TABLE_LEN: usize = 2048;
/// Most grid cells the solver allocates; beyond it cells grow past h.
const MAX_CELLS: f32 = 16.0e6;

/// SPH on the GPU.
pub struct WgpuSolver {
    ctx: &'static crate::GpuContext,
    buffers: Buffers,
    passes: Passes,
    dt: f32,
    n: usize,
    max_speed_limit: f32,
    rest_density: f32,
}

impl WgpuSolver {
    /// Uploads `world` and builds the pipelines; refuses settings the GPU loop lacks.
    pub fn new(p: &Pipeline, reg: &Registry, world: &World) -> Result<WgpuSolver> {
        unsupported(p)?;
        let ctx = crate::context()?;
        let sph = &p.sph;
        let h = sph.support_ratio * p.scene.spacing;
        let rest = sph.rest_density;
        let eos = reg.create::<EosKind>(&sph.eos.kind, &sph.eos.params)?;
        let (rho_lo, rho_hi) = (0.5 * rest, 2.0 * rest);
        let table: Vec<f32> = (0..EOS_TABLE_LEN)
            .map(|k| {
                let rho = rho_lo + (rho_hi - rho_lo) * k as f32 / (EOS_TABLE_LEN - 1) as f32;
                eos.pressure(rho, rest)
            })
            .collect();

        // The grid covers the domain, every particle, and room above an open top.
        let mut bounds = p.scene.domain;
        for x in &world.particles.position {
            bounds.grow(Vec3::from(*x));
        }
        bounds.max.y += p.scene.domain.size().y;
        let bounds = Aabb::new(bounds.min - Vec3::splat(h), bounds.max + Vec3::splat(h));
        let size = bounds.size();
        let cell = h.max((size.x * size.y * size.z / MAX_CELLS).cbrt());
        let dims = (size / cell).ceil().as_uvec3().max(glam::UVec3::ONE);
        let cells = (dims.x * dims.y * dims.z) as usize;
        let n = world.particles.len();

        let c = eos.speed_of_sound(rest).max(1e-6);
        let ts = &sph.time_step;
        let mut dt = if ts.adaptive {
            let mut dt = ts.cfl * h / c;
            if sph.viscosity > 0.0 {
                dt = dt.min(0.125 * h * h * rest / sph.viscosity);
            }
            let g = sph.gravity.length();
            if g > 0.0 {
                dt = dt.min(0.25 * (h / g).sqrt());
            }
            dt
        } else {
            ts.dt
        };
        dt = dt.clamp(ts.min_dt, ts.max_dt);

        let params = Params {
            origin: [bounds.min.x, bounds.min.y, bounds.min.z, cell],
            dims: [dims.x, dims.y, dims.z, cells as u32],
            counts: [
                n as u32,
                cells.div_ceil(256) as u32,
                u32::from(sph.pressure_form == PressureForm::Momentum),
                0,
            ],
            gravity: [sph.gravity.x, sph.gravity.y, sph.gravity.z, dt],
            fluid: [h, rest, sph.viscosity, sph.boundary.friction],
            eos: [rho_lo, rho_hi, EOS_TABLE_LEN as f32, 0.0],
        };
        let k = &sph.kernels;
        let kernels = KernelSources::new(reg, &k.density, &k.pressure, &k.viscosity)?;
        let buffers = Buffers::upload(ctx, world, cells, &table)?;
        let passes = Passes::new(ctx, &kernels, &buffers, &params)?;
        Ok(WgpuSolver {
            ctx,
            buffers,
            passes,
            dt,
            n,
            max_speed_limit: sph.max_speed,
            rest_density: rest,
        })
    }

    /// The adapter the solver runs on.
    pub fn adapter(&self) -> String {
        self.ctx.describe()
    }
}

/// The GPU loop covers the core of the method; settings it would ignore are refused.
fn unsupported(p: &Pipeline) -> Result<()> {
    let s = &p.sph;
    let mut missing = Vec::new();
    if s.surface_tension.coefficient > 0.0 {
        missing.push("surface tension");
    }
    if s.xsph > 0.0 {
        missing.push("XSPH");
    }
    if s.artificial_viscosity > 0.0 {
        missing.push("artificial viscosity");
    }
    if s.boundary.kind == BoundaryKind::Clamp {
        missing.push("clamp boundaries");
    }
    if p.erosion.is_some() {
        missing.push("erosion");
    }
    if missing.is_empty() {
        Ok(())
    } else {
        Err(Error::Invalid(format!(
            "the wgpu backend does not support {}; use sph.backend \"cpu\" or switch them off",
            missing.join(", ")
        )))
    }
}

impl Solver for WgpuSolver {
    fn name(&self) -> &str {
        "wgpu"
    }

    fn step(&mut self, world: &mut World) -> Result<StepStats> {
        let mut times = PhaseTimes::default();
        let t = Instant::now();
        self.passes.grid(self.ctx, &self.buffers)?;
        times.neighbors = ms(t);
        let t = Instant::now();
        self.passes.density(self.ctx)?;
        times.density = ms(t);
        let t = Instant::now();
        self.passes.forces(self.ctx)?;
        times.forces = ms(t);
        let t = Instant::now();
        self.passes.integrate(self.ctx)?;
        times.integrate = ms(t);
        world.step += 1;
        world.time += self.dt as f64;
        world.dt = self.dt;
        Ok(StepStats {
            dt: self.dt,
            times,
            ..StepStats::default()
        })
    }

    fn sync(&mut self, world: &mut World) -> Result<()> {
        let pos: Vec<[f32; 4]> =
            bytemuck::pod_collect_to_vec(&download(self.ctx, &self.buffers.pos)?);
        let vel: Vec<[f32; 4]> =
            bytemuck::pod_collect_to_vec(&download(self.ctx, &self.buffers.vel)?);
        let rho_p: Vec<[f32; 2]> =
            bytemuck::pod_collect_to_vec(&download(self.ctx, &self.buffers.rho_p)?);
        let p = &mut world.particles;
        for i in 0..self.n {
            p.position[i] = Vec3A::new(pos[i][0], pos[i][1], pos[i][2]);
            p.velocity[i] = Vec3A::new(vel[i][0], vel[i][1], vel[i][2]);
            if p.phase[i].is_dynamic() {
                p.density[i] = rho_p[i][0];
                p.pressure[i] = rho_p[i][1];
            } else {
                p.density[i] = self.rest_density;
            }
        }
        for i in 0..self.n {
            let (x, v) = (p.position[i], p.velocity[i]);
            let reason = if !x.is_finite() || !v.is_finite() {
                Some("non-finite position or velocity".to_string())
            } else if v.length() > self.max_speed_limit {
                Some(format!(
                    "speed {:.3} m/s exceeds sph.max_speed {}",
                    v.length(),
                    self.max_speed_limit
                ))
            } else {
                None
            };
            if let Some(reason) = reason {
                return Err(Error::BlowUp {
                    step: world.step,
                    time: world.time,
                    particle: i,
                    reason,
                });
            }
        }
        Ok(())
    }
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
