//! The files `spherode plugin new` writes: one small, working stage per kind, each with a
//! test of its table, so the crate builds, tests and loads before its author changes a line.

use super::templates_sim::{EROSION, KERNEL, PRESSURE};
use std::path::Path;

/// The kinds there is a template for.
pub const KINDS: [&str; 7] = [
    "integrator",
    "eos",
    "pressure_solver",
    "erosion",
    "kernel",
    "exporter",
    "renderer",
];

/// `Cargo.toml` of plugin `name` depending on the ABI crate at `abi`. The empty
/// `[workspace]` makes the crate its own workspace, so it builds the same inside another
/// workspace's folder (spherode's `plugins/`, say) as outside.
pub fn cargo_toml(name: &str, abi: &Path) -> String {
    format!(
        r#"[package]
name = "{name}"
version = "0.1.0"
edition = "2021"
publish = false

[lib]
# cdylib: the shared library spherode loads; rlib: what `cargo test` links.
crate-type = ["cdylib", "rlib"]

[dependencies]
spherode-plugin-abi = {{ path = {abi:?} }}

# Its own workspace: builds inside or outside another one.
[workspace]
"#,
        abi = abi.display().to_string()
    )
}

/// `src/lib.rs` for a plugin `name` of `kind`, or `None` for a kind without a template.
pub fn lib_rs(kind: &str, name: &str) -> Option<String> {
    let body = match kind {
        "integrator" => INTEGRATOR,
        "eos" => EOS,
        "pressure_solver" => PRESSURE,
        "erosion" => EROSION,
        "kernel" => KERNEL,
        "exporter" => EXPORTER,
        "renderer" => RENDERER,
        _ => return None,
    };
    let lib = format!(
        "{}{name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    Some(
        body.replace("@NAME@", name)
            .replace("@KIND@", kind)
            .replace("@LIB@", &lib),
    )
}

const INTEGRATOR: &str = r#"//! `@NAME@`: a spherode plugin with one @KIND@, `@NAME@.@KIND@`.
//!
//! `cargo build --release`, then `spherode --plugin target/release/@LIB@ stages` lists it;
//! name it in a pipeline as `sph: (integrator: (kind: "@NAME@.@KIND@"))`.

use spherode_plugin_abi::{
    declare_plugin, params_are_default, phase_is_dynamic, IntegratorStep, PluginIntegrator,
};
use std::ffi::CStr;

/// Semi-implicit Euler: v ← v + a·dt, x ← x + v·dt, then the forces at the new state.
pub struct Integrator;

impl PluginIntegrator for Integrator {
    const NAME: &'static CStr = c"@KIND@";
    const SUMMARY: &'static CStr = c"semi-implicit Euler (from spherode plugin new)";

    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(Integrator)
        } else {
            Err(format!("@NAME@.@KIND@ takes no params, got `{params}`"))
        }
    }

    fn step(&mut self, step: &mut IntegratorStep<'_>) -> Result<(), String> {
        let dt = step.dt();
        let s = step.arrays();
        for i in 0..s.phase.len() {
            if phase_is_dynamic(s.phase[i]) {
                for k in 0..3 {
                    s.velocity[i][k] += s.acceleration[i][k] * dt;
                    s.position[i][k] += s.velocity[i][k] * dt;
                }
            }
        }
        step.evaluate_forces()
    }
}

declare_plugin! {
    name: "@NAME@",
    integrators: [Integrator],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_declares_one_integrator_of_this_abi() {
        // SAFETY: the entry point returns a pointer to a static table.
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!(info.abi_version, spherode_plugin_abi::ABI_VERSION);
        assert_eq!(info.n_integrators, 1);
        assert!(Integrator::new("()").is_ok());
        assert!(Integrator::new("(dt: 1.0)").is_err());
    }
}
"#;

const EOS: &str = r#"//! `@NAME@`: a spherode plugin with one equation of state, `@NAME@.@KIND@`.
//!
//! `cargo build --release`, then `spherode --plugin target/release/@LIB@ stages` lists it;
//! name it in a pipeline as `sph: (eos: (kind: "@NAME@.@KIND@"))`.

use spherode_plugin_abi::{declare_plugin, params_are_default, PluginEos};
use std::ffi::CStr;

/// Müller's linear law p = c²(ρ − ρ0) with c = 20 m/s.
pub struct Eos {
    c: f32,
}

impl PluginEos for Eos {
    const NAME: &'static CStr = c"@KIND@";
    const SUMMARY: &'static CStr = c"linear p = c^2 (rho - rho0), c = 20 m/s (from spherode plugin new)";

    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(Eos { c: 20.0 })
        } else {
            Err(format!("@NAME@.@KIND@ takes no params, got `{params}`"))
        }
    }

    fn pressure(&self, density: f32, rest_density: f32) -> f32 {
        self.c * self.c * (density - rest_density)
    }

    fn speed_of_sound(&self, _rest_density: f32) -> f32 {
        self.c
    }
}

declare_plugin! {
    name: "@NAME@",
    equations_of_state: [Eos],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_density_has_no_pressure_and_the_table_is_this_abis() {
        let e = Eos::new("()").unwrap();
        assert_eq!(e.pressure(1000.0, 1000.0), 0.0);
        assert_eq!(e.pressure(1001.0, 1000.0), 400.0);
        // SAFETY: the entry point returns a pointer to a static table.
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!(info.abi_version, spherode_plugin_abi::ABI_VERSION);
        assert_eq!(info.n_equations_of_state, 1);
    }
}
"#;

const EXPORTER: &str = r#"//! `@NAME@`: a spherode plugin with one exporter, `@NAME@.@KIND@`.
//!
//! `cargo build --release`, then `spherode --plugin target/release/@LIB@ stages` lists it;
//! name it in a pipeline as `export: (exporters: [(kind: "@NAME@.@KIND@")])`.

use spherode_plugin_abi::{declare_plugin, params_are_default, FrameRef, PluginExporter};
use std::ffi::CStr;
use std::path::Path;

/// Writes `<out>/@NAME@/frame_NNNNN.xyz`: one `x y z` line per particle.
pub struct Exporter;

impl PluginExporter for Exporter {
    const NAME: &'static CStr = c"@KIND@";
    const SUMMARY: &'static CStr = c"XYZ text per frame (from spherode plugin new)";

    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(Exporter)
        } else {
            Err(format!("@NAME@.@KIND@ takes no params, got `{params}`"))
        }
    }

    fn write(&mut self, frame: &FrameRef<'_>, dir: &Path) -> Result<(), String> {
        let folder = dir.join("@NAME@");
        std::fs::create_dir_all(&folder).map_err(|e| e.to_string())?;
        let mut text = String::new();
        for x in frame.particles.position {
            text.push_str(&format!("{} {} {}\n", x[0], x[1], x[2]));
        }
        let path = folder.join(format!("frame_{:05}.xyz", frame.index));
        let tmp = path.with_extension("xyz.tmp");
        std::fs::write(&tmp, text).map_err(|e| e.to_string())?;
        std::fs::rename(&tmp, &path).map_err(|e| e.to_string())
    }
}

declare_plugin! {
    name: "@NAME@",
    exporters: [Exporter],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_declares_one_exporter_of_this_abi() {
        // SAFETY: the entry point returns a pointer to a static table.
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!(info.abi_version, spherode_plugin_abi::ABI_VERSION);
        assert_eq!(info.n_exporters, 1);
        assert!(Exporter::new("()").is_ok());
    }
}
"#;

const RENDERER: &str = r#"//! `@NAME@`: a spherode plugin with one CPU renderer, `@NAME@.@KIND@`.
//!
//! `cargo build --release`, then `spherode --plugin target/release/@LIB@ stages` lists it;
//! name it in a pipeline as `render: Some((renderer: (kind: "@NAME@.@KIND@")))`.

use spherode_plugin_abi::{
    declare_plugin, params_are_default, CameraC, LightingC, PluginRenderer, SplatsRef,
};
use std::ffi::CStr;

/// One pixel per splat centre in the splat's colour, over the background.
pub struct Renderer;

impl PluginRenderer for Renderer {
    const NAME: &'static CStr = c"@KIND@";
    const SUMMARY: &'static CStr = c"splat centres as dots (from spherode plugin new)";

    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(Renderer)
        } else {
            Err(format!("@NAME@.@KIND@ takes no params, got `{params}`"))
        }
    }

    fn render(
        &mut self,
        splats: &SplatsRef<'_>,
        camera: &CameraC,
        lighting: &LightingC,
        rgba: &mut Vec<u8>,
    ) -> Result<(), String> {
        let (w, h) = (camera.width as usize, camera.height as usize);
        let to8 = |c: f32| (c.clamp(0.0, 1.0) * 255.0) as u8;
        let bg = lighting.background.map(to8);
        for _ in 0..w * h {
            rgba.extend([bg[0], bg[1], bg[2], 255]);
        }
        let m = &camera.view_projection;
        for (x, c) in splats.position.iter().zip(splats.color) {
            let clip = |r: usize| m[r] * x[0] + m[4 + r] * x[1] + m[8 + r] * x[2] + m[12 + r];
            let cw = clip(3);
            if cw <= 0.0 {
                continue;
            }
            let px = ((clip(0) / cw * 0.5 + 0.5) * w as f32) as isize;
            let py = ((0.5 - clip(1) / cw * 0.5) * h as f32) as isize;
            if (0..w as isize).contains(&px) && (0..h as isize).contains(&py) {
                let i = (py as usize * w + px as usize) * 4;
                rgba[i..i + 3].copy_from_slice(&c.map(to8));
            }
        }
        Ok(())
    }
}

declare_plugin! {
    name: "@NAME@",
    renderers: [Renderer],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_declares_one_renderer_of_this_abi() {
        // SAFETY: the entry point returns a pointer to a static table.
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!(info.abi_version, spherode_plugin_abi::ABI_VERSION);
        assert_eq!(info.n_renderers, 1);
        assert!(Renderer::new("()").is_ok());
    }
}
"#;
