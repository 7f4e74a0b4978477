//! Assembling each pass's WGSL: the shared header, the kernels the pipeline chose, the pass.

use spherode_core::{Error, Result};
use spherode_sph::erosion::laws::wgsl_f32;
use spherode_sph::setup::{KernelSet, ResolvedKernel};

/// The kernel functions each pass may call, by role.
pub struct KernelSources {
    wgsl: String,
    /// The erosion law's `erosion_rate` (a law that always gives 0 when the pipeline does
    /// not erode, so the pass still builds).
    law: String,
}

impl KernelSources {
    /// The WGSL of the kernels resolved for density, pressure, viscosity and the colour
    /// field of surface tension, each kernel's
    /// functions given a prefix of its own so that two roles may share one kernel and two
    /// kernels may not collide.
    pub fn new(kernels: &KernelSet) -> Result<Self> {
        let mut wgsl = String::new();
        let mut included: Vec<String> = Vec::new();
        let mut prefix_of = |k: &ResolvedKernel, wgsl: &mut String| -> Result<String> {
            let prefix = format!("k{}_", included.len());
            if let Some(pos) = included.iter().position(|n| *n == k.name) {
                return Ok(format!("k{pos}_"));
            }
            let src = k.wgsl.as_deref().ok_or_else(|| {
                Error::Invalid(format!(
                    "kernel '{}' has no WGSL, so the wgpu backend cannot use it; pick another kernel or sph.backend \"cpu\"",
                    k.name
                ))
            })?;
            wgsl.push_str(&format!("// kernel '{}'\n", k.name));
            wgsl.push_str(&src.replace("kernel_", &prefix));
            wgsl.push('\n');
            included.push(k.name.clone());
            Ok(prefix)
        };
        let d = prefix_of(&kernels.density, &mut wgsl)?;
        let p = prefix_of(&kernels.pressure, &mut wgsl)?;
        let v = prefix_of(&kernels.viscosity, &mut wgsl)?;
        let t = prefix_of(&kernels.surface_tension, &mut wgsl)?;
        wgsl.push_str(&format!(
            "fn density_w(r: f32, h: f32) -> f32 {{ return {d}w(r, h); }}\n\
             fn density_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {{ return {d}grad_w(r, h); }}\n\
             fn pressure_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {{ return {p}grad_w(r, h); }}\n\
             fn viscosity_laplacian_w(r: f32, h: f32) -> f32 {{ return {v}laplacian_w(r, h); }}\n\
             fn tension_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {{ return {t}grad_w(r, h); }}\n\
             fn tension_laplacian_w(r: f32, h: f32) -> f32 {{ return {t}laplacian_w(r, h); }}\n"
        ));
        Ok(KernelSources {
            wgsl,
            law: NO_LAW.to_string(),
        })
    }

    /// These sources with the erosion law `law_wgsl` (its `fn erosion_rate`) for the erosion
    /// passes.
    pub fn with_law(mut self, law_wgsl: &str) -> Self {
        self.law = law_wgsl.to_string();
        self
    }

    /// Full source of one pass. The implicit solves' passes come in three variants,
    /// `_density`, `_divergence` (DFSPH's constant-density and divergence-free solves) and
    /// `_iisph` (IISPH's constant-density solve), which differ only in the `SOLVE` constant
    /// they are compiled with (0, 1, 2) and the `SLOT` of the solves' state they use (IISPH's
    /// is the constant-density one's).
    pub fn pass_source(&self, pass: &str) -> String {
        let (base, solve) = match pass.rsplit_once('_') {
            Some((base, "density")) if base.starts_with("dfsph_") => (base, Some(0)),
            Some((base, "divergence")) if base.starts_with("dfsph_") => (base, Some(1)),
            Some((base, "iisph")) if base.starts_with("dfsph_") => (base, Some(2)),
            _ => (pass, None),
        };
        let body = match base {
            "count" => include_str!("shaders/count.wgsl"),
            "scan_blocks" => include_str!("shaders/scan_blocks.wgsl"),
            "scan_sums" => include_str!("shaders/scan_sums.wgsl"),
            "add_offsets" => include_str!("shaders/add_offsets.wgsl"),
            "scatter" => include_str!("shaders/scatter.wgsl"),
            "density" => include_str!("shaders/density.wgsl"),
            "forces" => include_str!("shaders/forces.wgsl"),
            "integrate" => include_str!("shaders/integrate.wgsl"),
            "integrate_end" => include_str!("shaders/integrate_end.wgsl"),
            "clamp" => include_str!("shaders/clamp.wgsl"),
            "xsph" => include_str!("shaders/xsph.wgsl"),
            "xsph_apply" => include_str!("shaders/xsph_apply.wgsl"),
            "sort_cells" => include_str!("shaders/sort_cells.wgsl"),
            "reduce" => include_str!("shaders/reduce.wgsl"),
            "reduce_final" => include_str!("shaders/reduce_final.wgsl"),
            "dfsph_factor" => include_str!("shaders/dfsph_factor.wgsl"),
            "dfsph_rate" => include_str!("shaders/dfsph_rate.wgsl"),
            "dfsph_check" => include_str!("shaders/dfsph_check.wgsl"),
            "dfsph_kick" => include_str!("shaders/dfsph_kick.wgsl"),
            "dfsph_warm" => include_str!("shaders/dfsph_warm.wgsl"),
            "dfsph_warm_seed" => include_str!("shaders/dfsph_warm_seed.wgsl"),
            "dfsph_predict" => include_str!("shaders/dfsph_predict.wgsl"),
            "dfsph_drift" => include_str!("shaders/dfsph_drift.wgsl"),
            "dfsph_finish" => include_str!("shaders/dfsph_finish.wgsl"),
            "grains" => include_str!("shaders/grains.wgsl"),
            "erosion_load" => include_str!("shaders/erosion_load.wgsl"),
            "erosion_give" => include_str!("shaders/erosion_give.wgsl"),
            "erosion_gather" => include_str!("shaders/erosion_gather.wgsl"),
            "erosion_apply" => include_str!("shaders/erosion_apply.wgsl"),
            "erosion_fold" => include_str!("shaders/erosion_fold.wgsl"),
            "psi_target" => include_str!("shaders/psi_target.wgsl"),
            "psi_relax" => include_str!("shaders/psi_relax.wgsl"),
            other => panic!("no SPH pass called {other}"),
        };
        let neighbours = include_str!("shaders/neighbours.wgsl");
        let erosion = include_str!("shaders/erosion_common.wgsl");
        let figures = include_str!("shaders/erosion_figures.wgsl");
        let kernels = if matches!(base, "density" | "forces") {
            let mirror = include_str!("shaders/mirror.wgsl");
            format!("{}\n{neighbours}\n{mirror}", self.wgsl)
        } else if matches!(base, "xsph" | "grains" | "psi_target") {
            format!("{}\n{neighbours}", self.wgsl)
        } else if base == "erosion_load" {
            format!("{}\n{neighbours}\n{erosion}\n{}", self.wgsl, self.law)
        } else if matches!(base, "erosion_give" | "erosion_gather") {
            format!("{neighbours}\n{erosion}")
        } else if matches!(base, "erosion_apply" | "erosion_fold") {
            figures.to_string()
        } else if base == "psi_relax" {
            format!(
                "const PSI_RELAX_TIME: f32 = {};",
                wgsl_f32(spherode_sph::PSI_RELAX_TIME)
            )
        } else if matches!(base, "dfsph_factor" | "dfsph_rate" | "dfsph_kick") {
            let common = include_str!("shaders/dfsph_common.wgsl");
            let words = include_str!("shaders/dfsph_solve.wgsl");
            format!("{}\n{neighbours}\n{common}\n{words}", self.wgsl)
        } else if base == "dfsph_check" {
            include_str!("shaders/dfsph_solve.wgsl").to_string()
        } else if matches!(base, "reduce" | "reduce_final") {
            include_str!("shaders/reduce_common.wgsl").to_string()
        } else {
            String::new()
        };
        let solve = solve.map_or(String::new(), |s| {
            format!(
                "const SOLVE: u32 = {s}u;\nconst SLOT: u32 = {}u;\n",
                u32::from(s == 1)
            )
        });
        format!(
            "{}\n{solve}{kernels}\n{body}",
            include_str!("shaders/common.wgsl")
        )
    }
}

/// The erosion law of a pipeline that does not erode.
const NO_LAW: &str = "fn erosion_rate(tau: f32) -> f32 { return 0.0; }\n";

/// Every pass [`KernelSources::pass_source`] builds, for the tests that validate them all.
#[cfg(test)]
pub const PASSES: [&str; 41] = [
    "count",
    "scan_blocks",
    "scan_sums",
    "add_offsets",
    "scatter",
    "density",
    "forces",
    "integrate",
    "integrate_end",
    "clamp",
    "xsph",
    "xsph_apply",
    "sort_cells",
    "reduce",
    "reduce_final",
    "dfsph_factor",
    "dfsph_rate_density",
    "dfsph_rate_divergence",
    "dfsph_check_density",
    "dfsph_check_divergence",
    "dfsph_kick_density",
    "dfsph_kick_divergence",
    "dfsph_warm_density",
    "dfsph_warm_divergence",
    "dfsph_warm_seed_density",
    "dfsph_rate_iisph",
    "dfsph_check_iisph",
    "dfsph_kick_iisph",
    "dfsph_warm_iisph",
    "dfsph_warm_seed_iisph",
    "dfsph_predict",
    "dfsph_drift",
    "dfsph_finish",
    "grains",
    "erosion_load",
    "erosion_give",
    "erosion_gather",
    "erosion_apply",
    "erosion_fold",
    "psi_target",
    "psi_relax",
];

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::Registry;

    /// Parses and validates WGSL with naga: no adapter needed, so a broken shader fails
    /// here on any machine, not only where a GPU is found.
    fn validate(name: &str, src: &str) {
        let module = naga::front::wgsl::parse_str(src)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {e:?}"));
    }

    #[test]
    fn every_pass_validates_with_every_builtin_kernel() {
        let mut reg = Registry::new();
        spherode_sph::register_builtin(&mut reg);
        for kernel in ["poly6", "spiky", "viscosity", "cubic_spline"] {
            let mut p = spherode_core::Pipeline::default();
            p.sph.kernels.density = kernel.into();
            p.sph.kernels.pressure = kernel.into();
            let h = 0.02;
            let set = KernelSet::resolve(&p.sph.kernels, h, &reg).unwrap();
            let sources = KernelSources::new(&set).unwrap();
            for pass in PASSES {
                validate(&format!("{pass} with {kernel}"), &sources.pass_source(pass));
            }
        }
    }

    /// Each built-in erosion law brings WGSL that the erosion pass compiles with (the GPU
    /// erosion tests hold its rates to the CPU's).
    #[test]
    fn the_erosion_pass_validates_with_every_builtin_law() {
        use spherode_core::registry::ErosionLawKind;
        let mut reg = Registry::new();
        spherode_sph::register_builtin(&mut reg);
        let p = spherode_core::Pipeline::default();
        let set = KernelSet::resolve(&p.sph.kernels, 0.02, &reg).unwrap();
        for law in ["partheniades", "meyer_peter_mueller"] {
            let law = reg
                .create::<ErosionLawKind>(law, &ron::Value::Unit)
                .unwrap();
            let wgsl = law.wgsl().expect("a built-in law has WGSL");
            assert!(wgsl.contains("fn erosion_rate"), "{wgsl}");
            let sources = KernelSources::new(&set).unwrap().with_law(&wgsl);
            validate(law.name(), &sources.pass_source("erosion_load"));
        }
    }
}
