//! Registration of the renderers and the automatic software fallback.

use crate::cpu_splat::CpuSplat;
use crate::gpu::{GpuParams, GpuSplatRenderer, GpuStyle};
use serde::Deserialize;
use spherode_core::pipeline::StageSpec;
use spherode_core::registry::{parse_params, RendererKind};
use spherode_core::{Error, Registry, Renderer, Result};

/// The renderer used when a GPU one cannot be created.
pub const FALLBACK_RENDERER: &str = "cpu_splat";

/// `cpu_splat` takes no parameters; the struct exists so unknown keys are refused.
#[derive(Debug, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct CpuParams {}

/// Registers `splat`, `hq_splat`, `sphere_impostor` (wgpu) and `cpu_splat` (software).
pub fn register_builtin(reg: &mut Registry) {
    for (style, summary) in [
        (
            GpuStyle::Splat,
            "wgpu: oriented elliptical discs, ray–plane per fragment, Phong",
        ),
        (
            GpuStyle::HqSplat,
            "wgpu: Botsch et al. 2005 Gaussian-blended splats, deferred Phong",
        ),
        (
            GpuStyle::SphereImpostor,
            "wgpu: ray-traced sphere per point, exact depth",
        ),
    ] {
        reg.builtin::<RendererKind>(style.name(), summary, move |params| {
            let p: GpuParams = parse_params("renderer", style.name(), params)?;
            Ok(Box::new(GpuSplatRenderer::new(style, p)?) as Box<dyn Renderer>)
        });
    }
    reg.builtin::<RendererKind>(
        FALLBACK_RENDERER,
        "software splat rasterizer (rayon over tiles)",
        |params| {
            let _: CpuParams = parse_params("renderer", FALLBACK_RENDERER, params)?;
            Ok(Box::new(CpuSplat::new()) as Box<dyn Renderer>)
        },
    );
}

/// Creates the renderer `spec` names; when that fails for want of a GPU ([`Error::Gpu`]),
/// creates `cpu_splat` instead and returns a one-line warning saying so.
pub fn renderer_with_fallback(
    reg: &Registry,
    spec: &StageSpec,
) -> Result<(Box<dyn Renderer>, Option<String>)> {
    match reg.create::<RendererKind>(&spec.kind, &spec.params) {
        Ok(r) => Ok((r, None)),
        Err(Error::Gpu(msg)) => {
            let r = reg.create::<RendererKind>(FALLBACK_RENDERER, &ron::Value::Unit)?;
            let warning = format!(
                "warning: renderer '{}' needs a GPU ({msg}); using {FALLBACK_RENDERER} instead \
                 (install mesa-vulkan-drivers for a software Vulkan adapter)",
                spec.kind
            );
            Ok((r, Some(warning)))
        }
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_four_are_registered_and_params_are_checked() {
        let mut reg = Registry::new();
        register_builtin(&mut reg);
        assert_eq!(
            reg.names::<RendererKind>(),
            ["cpu_splat", "hq_splat", "sphere_impostor", "splat"]
        );
        let (r, warn) = renderer_with_fallback(&reg, &StageSpec::named("cpu_splat")).unwrap();
        assert_eq!((r.name(), warn), ("cpu_splat", None));
        let bad = StageSpec {
            kind: "cpu_splat".into(),
            params: ron::from_str("(tiles: 3)").unwrap(),
        };
        assert!(renderer_with_fallback(&reg, &bad).is_err());
        // With or without an adapter, a GPU renderer name yields a working renderer.
        let (r, warn) = renderer_with_fallback(&reg, &StageSpec::named("splat")).unwrap();
        assert!(r.name() == "splat" || warn.is_some_and(|w| w.contains("mesa-vulkan-drivers")));
    }
}
