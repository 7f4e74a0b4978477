//! Test-only plugin `testkit`: one stage of each kind that panics, so tests can check the
//! host reports panics and survives, and a working sampler that exercises the sampler table;
//! [`misbehave`] has the ABI 2 kinds' stages that break one host rule each.

pub mod misbehave;

use misbehave::*;
use spherode_plugin_abi::*;
use std::ffi::CStr;

/// A kernel whose every evaluation panics (creation succeeds).
pub struct PanickyKernel;

impl PluginKernel for PanickyKernel {
    const NAME: &'static CStr = c"panics";
    const SUMMARY: &'static CStr = c"test kernel that panics when evaluated";
    fn new(_: &str) -> Result<Self, String> {
        Ok(PanickyKernel)
    }
    fn w(&self, r: f32, _: f32) -> f32 {
        panic!("testkit kernel refuses to evaluate w({r})")
    }
    fn grad_w(&self, _: [f32; 3], _: f32) -> [f32; 3] {
        panic!("testkit kernel refuses to evaluate grad_w")
    }
    fn laplacian_w(&self, _: f32, _: f32) -> f32 {
        panic!("testkit kernel refuses to evaluate laplacian_w")
    }
}

/// A neighbor search that panics on every call.
pub struct PanickySearch;

impl PluginNeighborSearch for PanickySearch {
    const NAME: &'static CStr = c"panics";
    const SUMMARY: &'static CStr = c"test neighbor search that panics in find";
    fn new(_: &str) -> Result<Self, String> {
        Ok(PanickySearch)
    }
    fn find(
        &mut self,
        p: &[[f32; 3]],
        _: f32,
        _: &mut Vec<u32>,
        _: &mut Vec<u32>,
    ) -> Result<(), String> {
        panic!("testkit search refuses {} points", p.len())
    }
}

/// A sampler that panics on every call.
pub struct PanickySampler;

impl PluginSampler for PanickySampler {
    const NAME: &'static CStr = c"panics";
    const SUMMARY: &'static CStr = c"test sampler that panics in sample";
    fn new(_: &str) -> Result<Self, String> {
        Ok(PanickySampler)
    }
    fn sample(&self, _: &MeshRef<'_>, _: &SampleSpec) -> Result<SampleResult, String> {
        panic!("testkit sampler refuses to sample")
    }
}

/// A real sampler: `count` points, triangle `k % n_triangles` for point k, at barycentric
/// coordinates from a seeded generator, with face normals. Simple but deterministic and
/// always on the surface, which is what the host test checks.
pub struct RoundRobin;

impl PluginSampler for RoundRobin {
    const NAME: &'static CStr = c"round_robin";
    const SUMMARY: &'static CStr = c"test sampler: count points spread round-robin over triangles";
    fn new(params: &str) -> Result<Self, String> {
        if params_are_default(params) {
            Ok(RoundRobin)
        } else {
            Err(format!(
                "testkit.round_robin takes no params, got `{params}`"
            ))
        }
    }
    fn sample(&self, mesh: &MeshRef<'_>, spec: &SampleSpec) -> Result<SampleResult, String> {
        if mesh.triangles.is_empty() {
            return Err("the mesh has no triangles".into());
        }
        let mut state = spec.seed ^ 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            // xorshift64*: small, deterministic, good enough for a test sampler.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            ((state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32) / (1u64 << 24) as f32
        };
        let mut out = SampleResult::default();
        for k in 0..spec.count {
            let t = mesh.triangles[k % mesh.triangles.len()];
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            let (mut u, mut v) = (next(), next());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let p = [0, 1, 2].map(|i| a[i] + u * (b[i] - a[i]) + v * (c[i] - a[i]));
            let (e1, e2) = (
                [0, 1, 2].map(|i| b[i] - a[i]),
                [0, 1, 2].map(|i| c[i] - a[i]),
            );
            let n = [
                e1[1] * e2[2] - e1[2] * e2[1],
                e1[2] * e2[0] - e1[0] * e2[2],
                e1[0] * e2[1] - e1[1] * e2[0],
            ];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
                .sqrt()
                .max(f32::MIN_POSITIVE);
            out.positions.push(p);
            out.normals.push(n.map(|x| x / len));
        }
        out.triangles_used = spec.count.min(mesh.triangles.len());
        Ok(out)
    }
}

declare_plugin! {
    name: "testkit",
    kernels: [PanickyKernel],
    neighbor_searches: [PanickySearch],
    samplers: [PanickySampler, RoundRobin],
    integrators: [NanIntegrator, PanickyIntegrator],
    equations_of_state: [NanEos],
    pressure_solvers: [ShortPressure, NanPressure],
    erosion_models: [ImpossiblePhase, GreedyErosion],
    exporters: [PanickyExporter],
    renderers: [ShortImage],
    surfaces: [BadSurface],
}
