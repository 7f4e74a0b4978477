//! An example third-party plugin: the Wendland C2 kernel (3D), with its WGSL.
//!
//! W(r, h) = 21/(2π h³) (1 − q)⁴ (1 + 4q) for q = r/h < 1, zero beyond: normalized to one
//! over its support, with support radius h (Müller's convention), and — unlike the poly6 and
//! spiky pair — a single kernel that is smooth, positive and free of the pairing instability.
//! Built as a `cdylib`; `rlib` too so its maths can be unit-tested directly.

use spherode_plugin_abi::{declare_plugin, params_are_default, PluginKernel};
use std::f32::consts::PI;
use std::ffi::CStr;

/// 21 / (2π): the 3D normalization constant for support radius 1.
const SIGMA: f32 = 21.0 / (2.0 * PI);

/// The Wendland C2 kernel. It has no parameters: h arrives with every call.
#[derive(Debug, Clone, Copy, Default)]
pub struct WendlandC2;

impl PluginKernel for WendlandC2 {
    const NAME: &'static CStr = c"c2";
    const SUMMARY: &'static CStr = c"Wendland C2 kernel (3D, support h), with WGSL";

    fn new(params_ron: &str) -> Result<Self, String> {
        if params_are_default(params_ron) {
            Ok(WendlandC2)
        } else {
            Err(format!(
                "wendland.c2 takes no params (h comes from sph.h), got `{params_ron}`"
            ))
        }
    }

    fn w(&self, r: f32, h: f32) -> f32 {
        let q = r / h;
        if !(0.0..1.0).contains(&q) {
            return 0.0;
        }
        let t = 1.0 - q;
        let t2 = t * t;
        SIGMA / (h * h * h) * t2 * t2 * (1.0 + 4.0 * q)
    }

    /// ∇W = −20σ/h⁵ (1 − q)³ r: the factor q/r = 1/h cancels, so no division by r.
    fn grad_w(&self, r: [f32; 3], h: f32) -> [f32; 3] {
        let len = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let q = len / h;
        if q >= 1.0 {
            return [0.0; 3];
        }
        let t = 1.0 - q;
        let h2 = h * h;
        let s = -20.0 * SIGMA / (h2 * h2 * h) * t * t * t;
        [s * r[0], s * r[1], s * r[2]]
    }

    /// ∇²W = W'' + 2W'/r = −60σ/h⁵ (1 − q)² (1 − 2q).
    fn laplacian_w(&self, r: f32, h: f32) -> f32 {
        let q = r / h;
        if !(0.0..1.0).contains(&q) {
            return 0.0;
        }
        let t = 1.0 - q;
        let h2 = h * h;
        -60.0 * SIGMA / (h2 * h2 * h) * t * t * (1.0 - 2.0 * q)
    }

    fn wgsl(&self) -> Option<&'static CStr> {
        Some(WGSL)
    }
}

/// The same three functions in WGSL, for the wgpu backend.
pub const WGSL: &CStr = c"// Wendland C2 (3D), support radius h. From the spherode wendland plugin.
// Every global is named kernel_* so the wgpu backend's per-kernel renaming covers it too.
const kernel_sigma: f32 = 3.3422538; // 21 / (2 pi)

fn kernel_w(r: f32, h: f32) -> f32 {
    let q = r / h;
    if (q < 0.0 || q >= 1.0) {
        return 0.0;
    }
    let t = 1.0 - q;
    let t2 = t * t;
    return kernel_sigma / (h * h * h) * t2 * t2 * (1.0 + 4.0 * q);
}

fn kernel_grad_w(r: vec3<f32>, h: f32) -> vec3<f32> {
    let q = length(r) / h;
    if (q >= 1.0) {
        return vec3<f32>(0.0);
    }
    let t = 1.0 - q;
    let h2 = h * h;
    return (-20.0 * kernel_sigma / (h2 * h2 * h) * t * t * t) * r;
}

fn kernel_laplacian_w(r: f32, h: f32) -> f32 {
    let q = r / h;
    if (q < 0.0 || q >= 1.0) {
        return 0.0;
    }
    let t = 1.0 - q;
    let h2 = h * h;
    return -60.0 * kernel_sigma / (h2 * h2 * h) * t * t * (1.0 - 2.0 * q);
}
";

declare_plugin! {
    name: "wendland",
    kernels: [WendlandC2],
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f32 = 0.1;

    #[test]
    fn integrates_to_one_over_its_support() {
        let k = WendlandC2;
        let n = 4000;
        let dr = H / n as f32;
        let sum: f64 = (0..n)
            .map(|i| {
                let r = (i as f32 + 0.5) * dr;
                4.0 * std::f64::consts::PI * (r as f64).powi(2) * k.w(r, H) as f64 * dr as f64
            })
            .sum();
        assert!((sum - 1.0).abs() < 1e-4, "∫W dV = {sum}");
    }

    #[test]
    fn vanishes_at_the_support_radius_and_beyond() {
        let k = WendlandC2;
        assert_eq!(k.w(H, H), 0.0);
        assert_eq!(k.w(2.0 * H, H), 0.0);
        assert!(k.w(0.999 * H, H) < 1e-6 * k.w(0.0, H));
        assert_eq!(k.grad_w([H, 0.0, 0.0], H), [0.0; 3]);
        assert_eq!(k.laplacian_w(H, H), 0.0);
    }

    #[test]
    fn gradient_matches_a_finite_difference_of_w() {
        let k = WendlandC2;
        for &r in &[0.1 * H, 0.37 * H, 0.8 * H] {
            let e = 1e-4 * H;
            let fd = (k.w(r + e, H) - k.w(r - e, H)) / (2.0 * e);
            let g = k.grad_w([0.0, r, 0.0], H);
            assert!(
                (g[1] - fd).abs() < 1e-3 * fd.abs().max(1.0),
                "r={r}: {} vs {fd}",
                g[1]
            );
            assert_eq!((g[0], g[2]), (0.0, 0.0));
            assert!(g[1] < 0.0, "gradient points inward along +r");
        }
    }

    #[test]
    fn laplacian_matches_the_radial_formula_and_integrates_to_zero() {
        let k = WendlandC2;
        let r: f32 = 0.4 * H;
        let e = 1e-3 * H;
        let (wm, w0, wp) = (k.w(r - e, H), k.w(r, H), k.w(r + e, H));
        let fd = (wp - 2.0 * w0 + wm) / (e * e) + 2.0 / r * (wp - wm) / (2.0 * e);
        let lap = k.laplacian_w(r, H);
        assert!((lap - fd).abs() < 1e-2 * lap.abs(), "{lap} vs {fd}");
        let n = 4000;
        let dr = H / n as f32;
        let total: f64 = (0..n)
            .map(|i| {
                let r = (i as f32 + 0.5) * dr;
                (r as f64).powi(2) * k.laplacian_w(r, H) as f64 * dr as f64
            })
            .sum();
        let scale = (H as f64).powi(3) * k.laplacian_w(0.0, H).abs() as f64;
        assert!(total.abs() < 1e-4 * scale, "∫∇²W dV ∝ {total}");
    }

    #[test]
    fn refuses_params() {
        assert!(WendlandC2::new("()").is_ok());
        let err = WendlandC2::new("(h: 2.0)").unwrap_err();
        assert!(err.contains("takes no params"), "{err}");
    }

    #[test]
    fn wgsl_parses_and_validates_with_the_three_functions() {
        let src = WGSL.to_str().unwrap();
        let module = naga::front::wgsl::parse_str(src)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(src)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(src)));
        let names: Vec<_> = module
            .functions
            .iter()
            .filter_map(|(_, f)| f.name.clone())
            .collect();
        assert_eq!(names, ["kernel_w", "kernel_grad_w", "kernel_laplacian_w"]);
    }

    #[test]
    fn entry_table_describes_one_kernel() {
        let info = unsafe { &*spherode_plugin_entry() };
        assert_eq!(info.abi_version, spherode_plugin_abi::ABI_VERSION);
        assert_eq!(info.n_kernels, 1);
        assert_eq!((info.n_neighbor_searches, info.n_samplers), (0, 0));
        let name = unsafe { CStr::from_ptr(info.name) };
        assert_eq!(name.to_str().unwrap(), "wendland");
    }
}
