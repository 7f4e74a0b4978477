use super::StageSpec;
use glam::Vec3;
use serde::{Deserialize, Serialize};

/// The SPH solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SphSettings {
    /// Where the loop runs.
    pub backend: Backend,
    /// Rest density ρ0 (kg/m³).
    pub rest_density: f32,
    /// Support radius h as a multiple of the spacing.
    pub support_ratio: f32,
    /// Neighbor search (kind `neighbor_search`).
    pub neighbor_search: StageSpec,
    /// Kernel per role (kind `kernel`).
    pub kernels: KernelRoles,
    /// Equation of state (kind `eos`).
    pub eos: StageSpec,
    /// Pressure force form.
    pub pressure_form: PressureForm,
    /// Dynamic viscosity μ (Pa·s) for Müller's viscosity force (eq. 14).
    pub viscosity: f32,
    /// Monaghan artificial viscosity α (0 disables it).
    pub artificial_viscosity: f32,
    /// Colour-field surface tension.
    pub surface_tension: SurfaceTension,
    /// Gravity (m/s²).
    pub gravity: Vec3,
    /// XSPH velocity smoothing ε (0 disables it).
    pub xsph: f32,
    /// Walls of the domain.
    pub boundary: BoundarySettings,
    /// Time integrator (kind `integrator`).
    pub integrator: StageSpec,
    /// How pressure is found (kind `pressure_solver`): `wcsph` (the equation of state) or
    /// `dfsph` (Bender & Koschier's implicit divergence-free SPH).
    pub pressure_solver: StageSpec,
    /// Time step control.
    pub time_step: TimeStep,
    /// Blow-up guard: a speed above this stops the run (m/s).
    pub max_speed: f32,
    /// Reorder particles in memory along the spatial sort every this many steps (0: never).
    pub reorder_every: u32,
    /// Verlet skin of the CPU's neighbour lists, as a fraction of h (0: a search every
    /// step): the search reaches (1 + skin)·h and its lists serve, filtered to h, until a
    /// particle has moved half the skin. The lists are exactly the same; only the work
    /// changes (less for WCSPH's short steps, more for an implicit solver's long ones).
    pub neighbor_skin: f32,
}

impl Default for SphSettings {
    fn default() -> Self {
        SphSettings {
            backend: Backend::Cpu,
            rest_density: 1000.0,
            support_ratio: 2.0,
            neighbor_search: StageSpec::named("sorted_grid"),
            kernels: KernelRoles::default(),
            eos: StageSpec::named("tait"),
            pressure_form: PressureForm::Momentum,
            viscosity: 0.01,
            artificial_viscosity: 0.0,
            surface_tension: SurfaceTension::default(),
            gravity: Vec3::new(0.0, -9.81, 0.0),
            xsph: 0.0,
            boundary: BoundarySettings::default(),
            integrator: StageSpec::named("leapfrog"),
            pressure_solver: StageSpec::named("wcsph"),
            time_step: TimeStep::default(),
            max_speed: 100.0,
            reorder_every: 25,
            neighbor_skin: 0.1,
        }
    }
}

crate::string_enum! {
    /// The solver backend.
    pub enum Backend {
        /// rayon over particles.
        #[default]
        Cpu => "cpu",
        /// wgpu compute shaders.
        Wgpu => "wgpu",
    }
}

/// Kernel per role. The defaults use one kernel (Monaghan's cubic spline) for density and
/// the pressure gradient: with a consistent pair the discrete pressure force of a lattice at
/// rest balances gravity and conserves energy, which Müller's poly6/spiky pair (still there
/// by name) does not. Each role is a name (`"spiky"`) or a stage with params
/// (`(kind: "wendland.c2", params: (...))`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KernelRoles {
    /// Density summation.
    pub density: KernelChoice,
    /// Pressure gradient.
    pub pressure: KernelChoice,
    /// Viscosity Laplacian (Müller: viscosity, whose Laplacian is positive everywhere, so
    /// the force only dissipates).
    pub viscosity: KernelChoice,
    /// Colour field (Müller: poly6).
    pub surface_tension: KernelChoice,
}

impl Default for KernelRoles {
    fn default() -> Self {
        KernelRoles {
            density: "cubic_spline".into(),
            pressure: "cubic_spline".into(),
            viscosity: "viscosity".into(),
            surface_tension: "poly6".into(),
        }
    }
}

/// A kernel named by a bare string, or a full stage spec when it takes params.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum KernelChoice {
    /// A registered kernel with its default params.
    Name(String),
    /// A registered kernel with params of its own (plugin kernels).
    Spec(StageSpec),
}

impl KernelChoice {
    /// The registered name.
    pub fn kind(&self) -> &str {
        match self {
            KernelChoice::Name(n) => n,
            KernelChoice::Spec(s) => &s.kind,
        }
    }

    /// The params (`()` for a bare name).
    pub fn params(&self) -> ron::Value {
        match self {
            KernelChoice::Name(_) => ron::Value::Unit,
            KernelChoice::Spec(s) => s.params.clone(),
        }
    }
}

/// What a kernel role accepts, for the message when it gets something else.
pub const KERNEL_CHOICE_EXPECTED: &str =
    "expected a quoted kernel name (\"cubic_spline\") or (kind: \"...\", params: (...))";

impl<'de> Deserialize<'de> for KernelChoice {
    /// A string is a name, a struct a stage spec; anything else is refused with what a role
    /// takes (an untagged enum would only say that no variant matched).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error as _;
        match ron::Value::deserialize(d)? {
            ron::Value::String(name) => Ok(KernelChoice::Name(name)),
            v @ ron::Value::Map(_) => v
                .into_rust::<StageSpec>()
                .map(KernelChoice::Spec)
                .map_err(|e| D::Error::custom(format!("{KERNEL_CHOICE_EXPECTED}: {e}"))),
            _ => Err(D::Error::custom(KERNEL_CHOICE_EXPECTED)),
        }
    }
}

impl From<&str> for KernelChoice {
    fn from(name: &str) -> Self {
        KernelChoice::Name(name.to_string())
    }
}

impl std::fmt::Display for KernelChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.kind())
    }
}

crate::string_enum! {
    /// How the pressure force is symmetrized.
    pub enum PressureForm {
        /// Müller eq. 10: −Σ m_j (p_i + p_j)/(2ρ_j) ∇W.
        Symmetric => "symmetric",
        /// −Σ m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W, which conserves momentum exactly.
        #[default]
        Momentum => "momentum",
    }
}

/// Colour-field surface tension (Müller eqs. 15–19).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SurfaceTension {
    /// Tension coefficient σ (N/m); 0 disables the force.
    pub coefficient: f32,
    /// |n| threshold (1/m) above which a particle counts as surface.
    pub threshold: f32,
}

impl Default for SurfaceTension {
    fn default() -> Self {
        SurfaceTension {
            coefficient: 0.0,
            threshold: 7.0,
        }
    }
}

/// The domain walls.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BoundarySettings {
    /// How walls act.
    pub kind: BoundaryKind,
    /// Layers of wall particles (for `particles`).
    pub layers: u32,
    /// Wall friction (0 = free slip), as a viscosity multiplier.
    pub friction: f32,
    /// Restitution for `clamp` (0 = stick, 1 = elastic).
    pub restitution: f32,
    /// Leave the top face open.
    pub open_top: bool,
}

impl Default for BoundarySettings {
    fn default() -> Self {
        BoundarySettings {
            kind: BoundaryKind::Particles,
            layers: 2,
            friction: 0.1,
            restitution: 0.3,
            open_top: true,
        }
    }
}

crate::string_enum! {
    /// Wall model.
    pub enum BoundaryKind {
        /// Layers of static particles with Akinci volume weights.
        #[default]
        Particles => "particles",
        /// Reflect positions and velocities at the box faces.
        Clamp => "clamp",
    }
}

/// Time step control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimeStep {
    /// Adapt dt each step (CFL, viscous and force limits); otherwise use `dt`.
    pub adaptive: bool,
    /// Fixed step, and the first step when adaptive (s).
    pub dt: f32,
    /// CFL number λ in dt ≤ λ h / max(c, |v|).
    pub cfl: f32,
    /// Smallest step allowed (s); below it the run stops as unstable.
    pub min_dt: f32,
    /// Largest step allowed (s).
    pub max_dt: f32,
}

impl Default for TimeStep {
    fn default() -> Self {
        TimeStep {
            adaptive: true,
            dt: 1e-4,
            cfl: 0.4,
            min_dt: 1e-7,
            max_dt: 2e-3,
        }
    }
}
