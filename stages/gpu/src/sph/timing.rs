//! Phase times of a GPU step from timestamp queries, where the adapter has them: the step's
//! passes write six marks (its start, and the ends of the integrator's first part, the grid,
//! density, forces and the step), and two more around erosion where the pipeline erodes,
//! resolved and read back with the step's figures.

use crate::{checked, GpuContext};
use spherode_core::{Error, PhaseTimes, Result};

/// The marks, as query indices.
pub const START: u32 = 0;
/// End of the integrator's first part (and XSPH before it).
pub const INTEGRATED: u32 = 1;
/// End of the clamp walls and the grid.
pub const GRID: u32 = 2;
/// End of density and pressure.
pub const DENSITY: u32 = 3;
/// End of the forces.
pub const FORCES: u32 = 4;
/// Where the pipeline erodes: the end of the pass before the step's erosion (unless that
/// pass already ends with a mark of its own) and the start of the reductions after it, so
/// erosion is timed apart as on the CPU.
pub const ERODING: u32 = 5;
/// See [`ERODING`].
pub const ERODED: u32 = 6;
/// End of the step (the integrator's last part, erosion and the reductions).
pub const END: u32 = 7;
/// Marks are numbered in the order a step writes them: a pass with a begin and an end
/// mark may reset the queries numbered between them when it starts (wgpu on Vulkan does),
/// which would erase a mark an earlier pass wrote there.
const MARKS: u32 = 8;
/// The marks every step writes.
const EVERY_STEP: [u32; 6] = [START, INTEGRATED, GRID, DENSITY, FORCES, END];

/// The query set and the buffers its marks go through.
pub struct Timing {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    staging: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period_ns: f64,
}

impl Timing {
    /// Timestamp queries on `ctx`, or `None` when its device has no `TIMESTAMP_QUERY`.
    pub fn new(ctx: &GpuContext) -> Result<Option<Timing>> {
        if !ctx.has_timestamps() {
            return Ok(None);
        }
        let bytes = MARKS as u64 * 8;
        checked(ctx, "SPH timestamps", |d| {
            Some(Timing {
                set: d.create_query_set(&wgpu::QuerySetDescriptor {
                    label: Some("sph phases"),
                    ty: wgpu::QueryType::Timestamp,
                    count: MARKS,
                }),
                resolve: d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("sph phases (resolved)"),
                    size: bytes,
                    usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                }),
                staging: d.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("sph phases (read back)"),
                    size: bytes,
                    usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                    mapped_at_creation: false,
                }),
                period_ns: ctx.queue.get_timestamp_period() as f64,
            })
        })
    }

    /// What a pass writes: `begin` and `end` mark indices, if any.
    pub fn writes(
        &self,
        begin: Option<u32>,
        end: Option<u32>,
    ) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        (begin.is_some() || end.is_some()).then_some(wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: begin,
            end_of_pass_write_index: end,
        })
    }

    /// Resolves the marks and copies them for reading, at the end of the step's encoder.
    pub fn resolve(&self, enc: &mut wgpu::CommandEncoder) {
        enc.resolve_query_set(&self.set, 0..MARKS, &self.resolve, 0);
        enc.copy_buffer_to_buffer(&self.resolve, 0, &self.staging, 0, MARKS as u64 * 8);
    }

    /// The buffer the marks are read from, after the step.
    pub fn staging(&self) -> &wgpu::Buffer {
        &self.staging
    }

    /// The step's phase times (ms) from the marks' bytes (read from [`staging`]);
    /// `None` when they do not run forward (a clock that wrapped or an adapter that writes
    /// zeros). An `implicit` (DFSPH) step sets its marks in its own order: the ends of the
    /// forces, the solves and drift, the grid and the densities with their factors; the
    /// solves count as `pressure`, as on the CPU, with the small passes between them (the
    /// prediction v*, the drift, the output pressure), which no mark separates. A step that erodes has its erosion timed
    /// apart: from the mark `eroding` names (the end of the pass before it) to [`ERODED`].
    ///
    /// [`staging`]: Self::staging
    pub fn phases(
        &self,
        bytes: &[u8],
        implicit: bool,
        eroding: Option<u32>,
    ) -> Result<Option<PhaseTimes>> {
        let marks: [u64; MARKS as usize] =
            bytemuck::try_pod_read_unaligned(bytes.get(..MARKS as usize * 8).unwrap_or(&[]))
                .map_err(|e| Error::Gpu(format!("SPH timestamps: {e}")))?;
        let m = |k: u32| marks[k as usize];
        let backwards = EVERY_STEP.windows(2).any(|w| m(w[1]) < m(w[0]));
        let erosion_out_of_order = eroding.is_some_and(|from| {
            !(m(FORCES) <= m(from) && m(from) <= m(ERODED) && m(ERODED) <= m(END))
        });
        if backwards || erosion_out_of_order || m(END) == m(START) {
            return Ok(None);
        }
        let ms = |a: u32, b: u32| (m(b) - m(a)) as f64 * self.period_ns * 1e-6;
        // Erosion runs inside the step's last stretch, which otherwise counts as integration.
        let erosion = eroding.map_or(0.0, |from| ms(from, ERODED));
        if implicit {
            return Ok(Some(PhaseTimes {
                forces: ms(START, INTEGRATED),
                neighbors: ms(GRID, DENSITY),
                density: ms(DENSITY, FORCES),
                pressure: ms(INTEGRATED, GRID) + ms(FORCES, END) - erosion,
                integrate: 0.0,
                erosion,
            }));
        }
        Ok(Some(PhaseTimes {
            neighbors: ms(INTEGRATED, GRID),
            density: ms(GRID, DENSITY),
            forces: ms(DENSITY, FORCES),
            integrate: ms(START, INTEGRATED) + ms(FORCES, END) - erosion,
            erosion,
            ..PhaseTimes::default()
        }))
    }
}
