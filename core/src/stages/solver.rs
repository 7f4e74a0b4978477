use crate::error::Result;
use crate::world::World;

/// Wall-clock time per phase of one step, in milliseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct PhaseTimes {
    /// Neighbor search (and reordering).
    pub neighbors: f64,
    /// Density summation and equation of state.
    pub density: f64,
    /// Pressure, viscosity, surface tension and boundary forces (an implicit solver's
    /// non-pressure forces).
    pub forces: f64,
    /// An implicit pressure solver's iterations (its solves, with their warm starts): where
    /// DFSPH and IISPH spend most of a step, apart from the rest of the integration.
    pub pressure: f64,
    /// Time integration.
    pub integrate: f64,
    /// Erosion and deposition.
    pub erosion: f64,
}

impl PhaseTimes {
    /// Sum of all phases.
    pub fn total(&self) -> f64 {
        self.neighbors + self.density + self.forces + self.pressure + self.integrate + self.erosion
    }

    /// Adds another step's times.
    pub fn accumulate(&mut self, o: &PhaseTimes) {
        self.neighbors += o.neighbors;
        self.density += o.density;
        self.forces += o.forces;
        self.pressure += o.pressure;
        self.integrate += o.integrate;
        self.erosion += o.erosion;
    }
}

/// What one solver step reports.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StepStats {
    /// The time step taken (s).
    pub dt: f32,
    /// Largest particle speed after the step (m/s).
    pub max_speed: f32,
    /// Mean |ρ − ρ0| / ρ0 over fluid particles.
    pub density_error: f32,
    /// Time per phase.
    pub times: PhaseTimes,
    /// Mass eroded in this step (kg).
    pub eroded_mass: f64,
    /// Mass deposited in this step (kg).
    pub deposited_mass: f64,
    /// Iterations of an implicit pressure solver's density solve this step (0 for WCSPH).
    pub pressure_iterations: u32,
    /// Iterations of its divergence solve this step (0 for WCSPH).
    pub divergence_iterations: u32,
    /// The divergence solve's final mean error (the compressing rate of the dense fluid
    /// times dt, 0 for WCSPH): what the step left of the velocity field's divergence.
    pub divergence_error: f32,
}

/// Runs the simulation loop on some backend (`cpu` with rayon, `wgpu` compute).
pub trait Solver: Send {
    /// The backend name.
    fn name(&self) -> &str;
    /// Advances `world` by one (adaptive) step. A device backend may advance only the clock
    /// here and keep particle arrays on the device until [`Solver::sync`].
    fn step(&mut self, world: &mut World) -> Result<StepStats>;
    /// Fills the derived state of a fresh world (boundary weights ψ, densities, pressures,
    /// accelerations) without advancing it, so frame 0 is complete and another backend can
    /// start from it; the default does nothing.
    fn prepare(&mut self, _world: &mut World) -> Result<()> {
        Ok(())
    }
    /// Brings `world.particles` up to date with the backend's own copy (before a frame or a
    /// checkpoint is written): a device backend copies its buffers back; the CPU solver,
    /// which steps `world` directly, fills what only outputs read (the fluid's colour-field
    /// normals, which its steps leave out without surface tension). Read `world` after it.
    fn sync(&mut self, _world: &mut World) -> Result<()> {
        Ok(())
    }
    /// Where the backend keeps the particles on a device, a handle on them that a renderer
    /// on the same device can draw from without copying them to the host (the live viewer
    /// does). Its type is the backend crate's (`spherode_gpu::sph::DeviceParticles` for
    /// `wgpu`), found by downcasting; `None` for a backend that works on `world` itself.
    fn device_particles(&self) -> Option<std::sync::Arc<dyn std::any::Any + Send + Sync>> {
        None
    }
}
