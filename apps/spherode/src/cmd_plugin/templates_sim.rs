//! Templates of the simulation kinds beside the integrator and the equation of state:
//! a kernel, a pressure solver and an erosion model, each small, working and tested.

/// A Wendland C2 kernel (Wendland 1995), normalized in 3D.
pub const KERNEL: &str = r#"//! `@NAME@`: a spherode plugin with one kernel, `@NAME@.@KIND@`.
//!
//! `cargo build --release`, then `spherode --plugin target/release/@LIB@ stages` lists it;
//! name it in a pipeline as `sph: (kernels: (density: "@NAME@.@KIND@"))`.

use spherode_plugin_abi::{declare_plugin, params_are_default, PluginKernel};
use std::ffi::CStr;

/// 21 / (2π): the 3D normalization of Wendland C2 for support 1.
const SIGMA: f32 = 21.0 / (2.0 * std::f32::consts::PI);

/// Wendland C2: W = σ/h³ (1 − q)⁴ (1 + 4q), q = r/h < 1.
pub struct Kernel;

impl PluginKernel for Kernel {
    const NAME: &'static CStr = c"@KIND@";
    const SUMMARY: &'static CStr = c"Wendland C2 (from spherode plugin new)";

    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(Kernel)
        } else {
            Err(format!("@NAME@.@KIND@ takes no params, got `{params}`"))
        }
    }

    fn w(&self, r: f32, h: f32) -> f32 {
        let q = r / h;
        if !(0.0..1.0).contains(&q) {
            return 0.0;
        }
        let t = (1.0 - q) * (1.0 - q);
        SIGMA / (h * h * h) * t * t * (1.0 + 4.0 * q)
    }

    fn grad_w(&self, r: [f32; 3], h: f32) -> [f32; 3] {
        let q = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt() / h;
        if q >= 1.0 {
            return [0.0; 3];
        }
        let t = 1.0 - q;
        let s = -20.0 * SIGMA / (h * h * h * h * h) * t * t * t;
        r.map(|x| s * x)
    }

    fn laplacian_w(&self, r: f32, h: f32) -> f32 {
        let q = r / h;
        if !(0.0..1.0).contains(&q) {
            return 0.0;
        }
        let t = 1.0 - q;
        -60.0 * SIGMA / (h * h * h * h * h) * t * t * (1.0 - 2.0 * q)
    }
}

declare_plugin! {
    name: "@NAME@",
    kernels: [Kernel],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_kernel_integrates_to_one_and_vanishes_at_h() {
        let (k, h, n) = (Kernel, 0.1f32, 2000);
        let dr = h / n as f32;
        let integral: f32 = (0..n)
            .map(|i| {
                let r = (i as f32 + 0.5) * dr;
                4.0 * std::f32::consts::PI * r * r * k.w(r, h) * dr
            })
            .sum();
        assert!((integral - 1.0).abs() < 1e-3, "{integral}");
        assert_eq!(k.w(h, h), 0.0);
        // SAFETY: the entry point returns a pointer to a static table.
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!((info.abi_version, info.n_kernels), (spherode_plugin_abi::ABI_VERSION, 1));
    }
}
"#;

/// An explicit pressure solver: the linear state equation, then the pressure force.
pub const PRESSURE: &str = r#"//! `@NAME@`: a spherode plugin with one pressure solver, `@NAME@.@KIND@`.
//!
//! `cargo build --release`, then `spherode --plugin target/release/@LIB@ stages` lists it;
//! name it in a pipeline as `sph: (pressure_solver: (kind: "@NAME@.@KIND@"))`.

use spherode_plugin_abi::{
    declare_plugin, params_are_default, phase_is_dynamic, PluginPressureSolver, PressureInput,
    PressureStats,
};
use std::ffi::CStr;

/// p = c²·max(ρ − ρ0, 0) with c = 20 m/s, and a_i = −Σ_j (p_i/ρ_i² + p_j/ρ_j²) m_j∇W_ij
/// (walls: −p_i/ρ_i² ψ_b∇W_ib). Explicit: the time step keeps the speed of sound.
pub struct Pressure;

const C2: f32 = 400.0;

impl PluginPressureSolver for Pressure {
    const NAME: &'static CStr = c"@KIND@";
    const SUMMARY: &'static CStr = c"explicit state-equation pressure (from spherode plugin new)";
    const IMPLICIT: bool = false;

    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(Pressure)
        } else {
            Err(format!("@NAME@.@KIND@ takes no params, got `{params}`"))
        }
    }

    fn solve(
        &mut self,
        input: &PressureInput<'_>,
        acceleration: &mut Vec<[f32; 3]>,
        pressure: &mut Vec<f32>,
    ) -> Result<PressureStats, String> {
        let n = input.position.len();
        pressure.extend((0..n).map(|i| {
            if phase_is_dynamic(input.phase[i]) {
                C2 * (input.density[i] - input.rest_density[i]).max(0.0)
            } else {
                0.0
            }
        }));
        for i in 0..n {
            let mut a = [0.0f32; 3];
            if phase_is_dynamic(input.phase[i]) {
                let pi = pressure[i] / (input.density[i] * input.density[i]);
                for k in input.neighbors.range(i) {
                    let j = input.neighbors.indices[k] as usize;
                    let c = if phase_is_dynamic(input.phase[j]) {
                        pi + pressure[j] / (input.density[j] * input.density[j])
                    } else {
                        pi
                    };
                    for d in 0..3 {
                        a[d] -= c * input.pair_mass_grad[k][d];
                    }
                }
            }
            acceleration.push(a);
        }
        Ok(PressureStats { iterations: 1, residual: 0.0 })
    }
}

declare_plugin! {
    name: "@NAME@",
    pressure_solvers: [Pressure],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_declares_one_explicit_pressure_solver_of_this_abi() {
        // SAFETY: the entry point returns a pointer to a static table.
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!(info.abi_version, spherode_plugin_abi::ABI_VERSION);
        assert_eq!(info.n_pressure_solvers, 1);
        // SAFETY: the table holds one pressure-solver table.
        assert_eq!(unsafe { (*info.pressure_solvers).implicit }, 0);
        assert!(Pressure::new("()").is_ok());
    }
}
"#;

/// A detachment model: solids under a traction stress above a threshold come loose.
pub const EROSION: &str = r#"//! `@NAME@`: a spherode plugin with one erosion model, `@NAME@.@KIND@`.
//!
//! `cargo build --release`, then `spherode --plugin target/release/@LIB@ stages` lists it;
//! name it in a pipeline as `erosion: Some((model: (kind: "@NAME@.@KIND@")))`.

use spherode_plugin_abi::{
    declare_plugin, params_are_default, ErosionChange, ErosionContextC, NeighborsRef,
    ParticlesRef, PluginErosion, EROSION_DETACH, PHASE_SOLID,
};
use std::ffi::CStr;

/// Detaches every solid particle whose traction per spacing² exceeds 10 Pa. The host checks
/// the changes and keeps the mass bookkeeping.
pub struct Erosion;

/// The stress (Pa) above which a solid particle detaches.
const CRITICAL_STRESS: f32 = 10.0;

impl PluginErosion for Erosion {
    const NAME: &'static CStr = c"@KIND@";
    const SUMMARY: &'static CStr = c"detach solids above 10 Pa of traction (from spherode plugin new)";

    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(Erosion)
        } else {
            Err(format!("@NAME@.@KIND@ takes no params, got `{params}`"))
        }
    }

    fn update(
        &mut self,
        p: &ParticlesRef<'_>,
        _neighbors: &NeighborsRef<'_>,
        ctx: &ErosionContextC,
        changes: &mut Vec<ErosionChange>,
    ) -> Result<(), String> {
        let area = ctx.spacing * ctx.spacing;
        for (i, t) in p.traction.iter().enumerate() {
            let stress = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt() / area;
            if p.phase[i] == PHASE_SOLID && stress > CRITICAL_STRESS {
                changes.push(ErosionChange { particle: i as u32, kind: EROSION_DETACH, other: 0, amount: 0.0 });
            }
        }
        Ok(())
    }
}

declare_plugin! {
    name: "@NAME@",
    erosion_models: [Erosion],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_declares_one_erosion_model_of_this_abi() {
        // SAFETY: the entry point returns a pointer to a static table.
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!(info.abi_version, spherode_plugin_abi::ABI_VERSION);
        assert_eq!(info.n_erosion_models, 1);
        assert!(Erosion::new("()").is_ok());
    }
}
"#;
