//! Borrowed views of the host's per-step data: the particle arrays and the CSR
//! neighbourhoods, as `repr(C)` pointer + length pairs.
//!
//! The host packs `glam::Vec3A` (16 bytes, padded) into `[f32; 3]` before it lends vectors,
//! so a plugin never sees padding bytes.

/// [`ParticlesView::phase`] code of moving fluid (the same codes PLY files carry).
pub const PHASE_FLUID: u8 = 0;
/// Phase code of an erodible solid particle (static until it erodes).
pub const PHASE_SOLID: u8 = 1;
/// Phase code of eroded solid carried by the fluid (moves like fluid).
pub const PHASE_SEDIMENT: u8 = 2;
/// Phase code of a static wall particle of the domain box (never erodes).
pub const PHASE_BOUNDARY: u8 = 3;

/// True for the phases an integrator moves (fluid and sediment).
pub const fn phase_is_dynamic(code: u8) -> bool {
    matches!(code, PHASE_FLUID | PHASE_SEDIMENT)
}

/// Every particle array of a world, lent read-only for one call. Each pointer holds `n`
/// elements (or is dangling when `n` is 0).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct ParticlesView {
    /// Number of particles.
    pub n: usize,
    /// Positions (m).
    pub position: *const [f32; 3],
    /// Velocities (m/s).
    pub velocity: *const [f32; 3],
    /// Accelerations of the last force evaluation (m/s²).
    pub acceleration: *const [f32; 3],
    /// Densities (kg/m³).
    pub density: *const f32,
    /// Pressures (Pa).
    pub pressure: *const f32,
    /// Masses (kg).
    pub mass: *const f32,
    /// Phase codes ([`PHASE_FLUID`] …).
    pub phase: *const u8,
    /// Boundary volume weight ψ of static particles (Akinci 2012), 0 for dynamic ones.
    pub psi: *const f32,
    /// Force the fluid exerted on each static particle in the last step (N).
    pub traction: *const [f32; 3],
    /// Per phase: erodible mass left (solid, kg), carried sediment (fluid, kg), rest time
    /// on the bed (sediment, s).
    pub sediment: *const f32,
    /// Stable particle ids.
    pub id: *const u32,
}

/// CSR neighbourhoods lent for one call: particle `i`'s neighbours are
/// `indices[offsets[i]..offsets[i + 1]]`, ascending, itself included. The host checked the
/// offsets and indices before lending them.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct NeighborsView {
    /// Number of particles (`offsets` holds `n + 1` entries).
    pub n: usize,
    /// Start of each particle's list.
    pub offsets: *const u32,
    /// Neighbour indices, `n_indices` of them.
    pub indices: *const u32,
    /// Length of `indices`.
    pub n_indices: usize,
}
