//! Erosion on the device: the built-in models `shear_threshold` and `sediment_transport`
//! (`spherode_sph::erosion`) with their law's own WGSL, the sediment grains' drag, and the
//! walls' ψ relaxing after a change, encoded in the step's one submission.
//!
//! After the integrator's last part, at the grid and densities of the step's evaluation (as
//! the CPU's model reads the step's neighbour lists):
//!
//! 1. `erosion_load`: the shear stress on every exposed solid, the law's rate and the mass
//!    it spends;
//! 2. `erosion_give`, `erosion_gather` (`sediment_transport`): what every particle gives and
//!    what it gathers from its givers, each writing only its own entry;
//! 3. `erosion_apply`: mass and sediment booked, solids detached, grains deposited, the
//!    step's figures folded per workgroup; `erosion_fold` folds them whole;
//! 4. `psi_target` (only when the figures say something detached or deposited) and
//!    `psi_relax`: the walls' ψ toward Akinci's weights of the walls as they now are.
//!
//! Grains move by `grains.wgsl` in every evaluation. Every transfer is taken from one
//! particle and given to others in the same step, so total mass changes only by f32
//! round-off, as on the CPU.

use super::buffers::{readable, zeroed, STORAGE};
use super::passes::{build, Pass};
use super::shader::KernelSources;
use crate::{checked, GpuContext};
use spherode_core::{ErosionLaw, Error, Result, World};
use spherode_sph::erosion::{SedimentTransport, ShearThreshold, StressSource};
use spherode_sph::setup::SphSetup;

/// The erosion model as the device runs it: which model, its numbers for `Params`, and its
/// law's WGSL.
#[derive(Debug, Clone)]
pub struct DeviceErosion {
    /// `Params::erosion`: spacing, ρ0·C_f, suspended fraction, rest time.
    pub erosion: [f32; 4],
    /// `Params::transport`: capacity, settling speed, deposition speed, contact distance.
    pub transport: [f32; 4],
    /// `Params::erosion_flags`: model, stress measure, deposit on walls, unused.
    pub flags: [u32; 4],
    /// The law's `fn erosion_rate(tau: f32) -> f32`.
    pub law: String,
}

impl DeviceErosion {
    /// The set-up's model for the device, `None` when the pipeline does not erode; refuses,
    /// naming the key, a model or law that exists only on the host (a plugin's).
    pub fn resolve(setup: &SphSetup) -> Result<Option<DeviceErosion>> {
        let Some(model) = &setup.erosion else {
            return Ok(None);
        };
        let any = model.as_any();
        let spacing = setup.spacing;
        let rho0 = setup.pipeline.sph.rest_density;
        let (erosion, transport, flags, law) =
            if let Some(m) = any.and_then(|a| a.downcast_ref::<ShearThreshold>()) {
                let q = m.params();
                (
                    [spacing, rho0 * q.friction_coefficient, 0.0, 0.0],
                    [0.0; 4],
                    [1, stress_code(q.stress), 0, 0],
                    m.law(),
                )
            } else if let Some(m) = any.and_then(|a| a.downcast_ref::<SedimentTransport>()) {
                let q = m.params();
                (
                    [
                        spacing,
                        rho0 * q.friction_coefficient,
                        q.suspended_fraction,
                        q.rest_time,
                    ],
                    [
                        q.capacity,
                        q.settling_speed,
                        q.deposition_speed,
                        q.contact_distance * spacing,
                    ],
                    [2, stress_code(q.stress), u32::from(q.deposit_on_walls), 0],
                    m.law(),
                )
            } else {
                return Err(Error::Invalid(format!(
                    "the wgpu backend does not support erosion.model.kind \"{}\" (it runs \
                     \"shear_threshold\" and \"sediment_transport\" on the device); use \
                     sph.backend \"cpu\"",
                    model.name()
                )));
            };
        Ok(Some(DeviceErosion {
            erosion,
            transport,
            flags,
            law: law_wgsl(law.as_ref())?,
        }))
    }
}

fn stress_code(s: StressSource) -> u32 {
    match s {
        StressSource::Velocity => 0,
        StressSource::Traction => 1,
    }
}

fn law_wgsl(law: &dyn ErosionLaw) -> Result<String> {
    law.wgsl().ok_or_else(|| {
        Error::Invalid(format!(
            "the wgpu backend does not support erosion.law \"{}\": it has no WGSL (the \
             built-in laws \"partheniades\" and \"meyer_peter_mueller\" do); use sph.backend \
             \"cpu\"",
            law.name()
        ))
    })
}

/// The erosion arrays on the device.
pub struct ErosionBuffers {
    /// Per particle (mass, sediment, ψ target, depth); see `shaders/erosion_common.wgsl`.
    pub state: wgpu::Buffer,
    /// Per particle (spent, share, out, rest), the erosion passes' scratch.
    pub give: wgpu::Buffer,
    /// Per particle, the mass gathered this step.
    pub gain: wgpu::Buffer,
    /// Per workgroup, the apply pass's figures.
    pub partials: wgpu::Buffer,
    /// The step's figures (eroded and deposited mass as f32 bits, detached, settled).
    pub figures: wgpu::Buffer,
    /// Host-readable copy of `figures`.
    pub figures_staging: wgpu::Buffer,
}

impl ErosionBuffers {
    /// The arrays for `world`: each particle's mass, sediment, ψ target (the world's own
    /// while walls relax, else its ψ) and depth.
    pub fn upload(ctx: &GpuContext, world: &World) -> Result<ErosionBuffers> {
        use wgpu::util::DeviceExt;
        let p = &world.particles;
        let n = p.len();
        let relaxing = p.psi_target.len() == n;
        let state: Vec<[f32; 4]> = (0..n)
            .map(|i| {
                let target = if relaxing { p.psi_target[i] } else { p.psi[i] };
                let depth = p.depth.get(i).copied().unwrap_or(0.0);
                [p.mass[i], p.sediment[i], target, depth]
            })
            .collect();
        checked(ctx, "erosion buffers", |d| {
            let zeroed = |label: &str, size: usize| zeroed(d, label, size);
            ErosionBuffers {
                state: d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("erosion state"),
                    contents: bytemuck::cast_slice(&state),
                    usage: STORAGE,
                }),
                give: zeroed("erosion give", n * 16),
                gain: zeroed("erosion gain", n * 4),
                partials: zeroed("erosion partials", n.div_ceil(256).max(1) * 16),
                figures: zeroed("erosion figures", 16),
                figures_staging: readable(d, "erosion figures (read back)", 16),
            }
        })
    }
}

/// What one step's erosion did to the mass, read back with the step's figures (the counts
/// of detached and deposited particles beside them stay on the device, where
/// `psi_target.wgsl` reads them).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ErosionFigures {
    /// Mass taken off solids (kg).
    pub eroded_mass: f32,
    /// Mass put back onto the bed (kg).
    pub deposited_mass: f32,
}

impl ErosionFigures {
    /// The figures from the 16 bytes `erosion_fold.wgsl` wrote (mass eroded and deposited
    /// as f32 bits, then the two counts).
    pub fn from_bytes(bytes: &[u8]) -> Result<ErosionFigures> {
        let w: [u32; 4] = bytemuck::try_pod_read_unaligned(bytes.get(..16).unwrap_or(&[]))
            .map_err(|e| Error::Gpu(format!("erosion figures: {e}")))?;
        Ok(ErosionFigures {
            eroded_mass: f32::from_bits(w[0]),
            deposited_mass: f32::from_bits(w[1]),
        })
    }
}

/// The erosion passes, bound to the solver's buffers.
pub struct ErosionPasses {
    /// Sediment grains' accelerations, after the forces of every evaluation.
    pub grains: Pass,
    /// The step's erosion, in order.
    pub step: Vec<Pass>,
}

impl ErosionPasses {
    /// Compiles the passes `model` needs.
    pub fn new(
        ctx: &GpuContext,
        k: &KernelSources,
        uniform: &wgpu::Buffer,
        b: &super::Buffers,
        e: &ErosionBuffers,
        model: &DeviceErosion,
        n: u32,
    ) -> Result<ErosionPasses> {
        let groups = n.div_ceil(256).max(1);
        let make = |name: &'static str, buffers: &[&wgpu::Buffer], workgroups: u32| {
            build(ctx, k, name, uniform, buffers, workgroups)
        };
        let grid = [&b.cell_start, &b.cell_count, &b.sorted];
        let mut step = vec![make(
            "erosion_load",
            &[
                &b.pos, &b.vel, &b.phase, grid[0], grid[1], grid[2], &b.rho_p, &e.state, &e.give,
            ],
            groups,
        )?];
        if model.flags[0] == 2 {
            step.push(make(
                "erosion_give",
                &[
                    &b.pos, &b.vel, &b.phase, grid[0], grid[1], grid[2], &e.state, &e.give,
                ],
                groups,
            )?);
            step.push(make(
                "erosion_gather",
                &[
                    &b.pos, &b.phase, grid[0], grid[1], grid[2], &e.give, &e.gain,
                ],
                groups,
            )?);
        }
        step.push(make(
            "erosion_apply",
            &[
                &b.pos,
                &b.vel,
                &b.phase,
                &e.state,
                &e.give,
                &e.gain,
                &e.partials,
            ],
            groups,
        )?);
        step.push(make("erosion_fold", &[&e.partials, &e.figures], 1)?);
        step.push(make(
            "psi_target",
            &[
                &b.pos, &b.phase, grid[0], grid[1], grid[2], &e.figures, &e.state,
            ],
            groups,
        )?);
        step.push(make("psi_relax", &[&b.pos, &b.phase, &e.state], groups)?);
        let grains = make(
            "grains",
            &[
                &b.pos, &b.vel, &b.phase, grid[0], grid[1], grid[2], &b.rho_p, &b.acc,
            ],
            groups,
        )?;
        Ok(ErosionPasses { grains, step })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::pipeline::{ErosionSettings, SolidSpec, StageSpec};
    use spherode_core::{ErosionContext, ErosionModel, ErosionStats, Neighborhoods, Registry};

    /// A model that exists only on the host, as a plugin's does.
    struct HostOnly;

    impl ErosionModel for HostOnly {
        fn name(&self) -> &str {
            "mine.host_only"
        }
        fn update(
            &self,
            _: &mut World,
            _: &Neighborhoods,
            _: &ErosionContext,
            _: f32,
        ) -> ErosionStats {
            ErosionStats::default()
        }
    }

    fn setup(kind: &str) -> SphSetup {
        let mut reg = Registry::new();
        spherode_sph::register_builtin(&mut reg);
        let mut p = spherode_core::Pipeline::default();
        p.scene.solids = vec![SolidSpec {
            mesh: "bed.obj".into(),
            ..Default::default()
        }];
        p.erosion = Some(ErosionSettings {
            model: StageSpec::named(kind),
            law: None,
        });
        SphSetup::resolve(&p, &reg).unwrap()
    }

    #[test]
    fn the_builtin_models_run_on_the_device_and_a_host_only_one_is_refused_by_key() {
        let e = DeviceErosion::resolve(&setup("shear_threshold"))
            .unwrap()
            .unwrap();
        assert_eq!(e.flags[0], 1);
        let e = DeviceErosion::resolve(&setup("sediment_transport"))
            .unwrap()
            .unwrap();
        assert_eq!(e.flags[0], 2);
        assert!(e.law.contains("fn erosion_rate"), "{}", e.law);
        let mut s = setup("shear_threshold");
        s.erosion = Some(Box::new(HostOnly));
        let err = DeviceErosion::resolve(&s).unwrap_err().to_string();
        assert!(
            err.contains("erosion.model.kind") && err.contains("mine.host_only"),
            "{err}"
        );
    }
}
