//! The uniform block every SPH pass reads (layout matches `shaders/common.wgsl`).

use bytemuck::{Pod, Zeroable};

/// Solver constants for the GPU, packed in vec4s so the WGSL and Rust layouts agree
/// without padding rules.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct Params {
    /// xyz: grid origin, w: cell size.
    pub origin: [f32; 4],
    /// nx, ny, nz, number of cells.
    pub dims: [u32; 4],
    /// particles, scan blocks, pressure form (0 symmetric, 1 momentum), unused.
    pub counts: [u32; 4],
    /// xyz: gravity, w: dt.
    pub gravity: [f32; 4],
    /// h, rest density, dynamic viscosity, wall friction.
    pub fluid: [f32; 4],
    /// density at the EOS table's start and end, table length, unused.
    pub eos: [f32; 4],
    /// artificial viscosity α, speed of sound c, XSPH ε, the blow-up guard's max speed.
    pub extra: [f32; 4],
    /// xyz: the domain's low corner, w: clamp restitution.
    pub domain_lo: [f32; 4],
    /// xyz: the domain's high corner, w: 1 when the top is open.
    pub domain_hi: [f32; 4],
    /// surface tension σ, the colour field's |n| threshold, unused, unused.
    pub tension: [f32; 4],
    /// The integrator's coefficients: q and k before the evaluation, c and w after it
    /// (`shaders/integrate.wgsl`, `integrate_end.wgsl`).
    pub scheme: [f32; 4],
    /// DFSPH (`shaders/dfsph_check.wgsl`): the constant-density and divergence solves'
    /// mean-error bounds, and the least and most iterations of each.
    pub dfsph: [f32; 4],
    /// 1 when an implicit solver owns pressure (the forces pass leaves it out), 1 when DFSPH
    /// starts from last step's stiffness, 1 when the clamp faces are mirrors
    /// (`shaders/mirror.wgsl`), and the least iterations of DFSPH's divergence solve.
    pub flags: [u32; 4],
    /// The walls as the CPU's `wall_accel` has them: wall-friction viscosity, the calibrated
    /// wall weight κ, 0 (unused), the grains' contact distance with static particles.
    pub walls: [f32; 4],
    /// Sediment grains' drag (`shaders/grains.wgsl`): the Shepard fill norm, buoyancy ρ/ρs,
    /// relaxation time τp, bed friction.
    pub grains: [f32; 4],
    /// Erosion: spacing, ρ0·C_f of the quadratic friction law, the suspended fraction, the
    /// rest time a grain needs to deposit.
    pub erosion: [f32; 4],
    /// Sediment transport: capacity K_c, settling speed w_s, deposition speed, contact
    /// distance (m).
    pub transport: [f32; 4],
    /// The erosion model (0 none, 1 `shear_threshold`, 2 `sediment_transport`), the stress
    /// measure (0 velocity, 1 traction), 1 when grains deposit on walls, unused.
    pub erosion_flags: [u32; 4],
}
