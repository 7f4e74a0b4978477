//! Stages of the ABI 2 kinds that break the host's rules on purpose, one rule each, so
//! tests can check every refusal names the plugin and the stage, and that panics are
//! contained.

use spherode_plugin_abi::*;
use std::ffi::CStr;

/// An integrator that moves the first dynamic particle to NaN after a correct force call.
pub struct NanIntegrator;

impl PluginIntegrator for NanIntegrator {
    const NAME: &'static CStr = c"nan";
    const SUMMARY: &'static CStr = c"test integrator that returns a NaN position";
    fn new(_: &str) -> Result<Self, String> {
        Ok(NanIntegrator)
    }
    fn step(&mut self, step: &mut IntegratorStep<'_>) -> Result<(), String> {
        step.evaluate_forces()?;
        let s = step.arrays();
        if let Some(i) = s.phase.iter().position(|&p| phase_is_dynamic(p)) {
            s.position[i][1] = f32::NAN;
        }
        Ok(())
    }
}

/// An integrator that panics in its step.
pub struct PanickyIntegrator;

impl PluginIntegrator for PanickyIntegrator {
    const NAME: &'static CStr = c"panics";
    const SUMMARY: &'static CStr = c"test integrator that panics";
    fn new(_: &str) -> Result<Self, String> {
        Ok(PanickyIntegrator)
    }
    fn step(&mut self, step: &mut IntegratorStep<'_>) -> Result<(), String> {
        panic!("testkit integrator refuses {} particles", step.len())
    }
}

/// An equation of state that is NaN above twice the rest density.
pub struct NanEos;

impl PluginEos for NanEos {
    const NAME: &'static CStr = c"nan";
    const SUMMARY: &'static CStr = c"test EOS that is NaN above 2 rest densities";
    fn new(_: &str) -> Result<Self, String> {
        Ok(NanEos)
    }
    fn pressure(&self, density: f32, rest: f32) -> f32 {
        if density > 2.0 * rest {
            f32::NAN
        } else {
            density - rest
        }
    }
    fn speed_of_sound(&self, _: f32) -> f32 {
        10.0
    }
}

/// A pressure solver that returns one acceleration too few.
pub struct ShortPressure;

impl PluginPressureSolver for ShortPressure {
    const NAME: &'static CStr = c"short";
    const SUMMARY: &'static CStr = c"test pressure solver that returns n - 1 accelerations";
    const IMPLICIT: bool = true;
    fn new(_: &str) -> Result<Self, String> {
        Ok(ShortPressure)
    }
    fn solve(
        &mut self,
        input: &PressureInput<'_>,
        acceleration: &mut Vec<[f32; 3]>,
        pressure: &mut Vec<f32>,
    ) -> Result<PressureStats, String> {
        let n = input.position.len();
        acceleration.resize(n.saturating_sub(1), [0.0; 3]);
        pressure.resize(n, 0.0);
        Ok(PressureStats::default())
    }
}

/// A pressure solver that returns a NaN pressure for the first dynamic particle.
pub struct NanPressure;

impl PluginPressureSolver for NanPressure {
    const NAME: &'static CStr = c"nan";
    const SUMMARY: &'static CStr = c"test pressure solver that returns a NaN pressure";
    const IMPLICIT: bool = true;
    fn new(_: &str) -> Result<Self, String> {
        Ok(NanPressure)
    }
    fn solve(
        &mut self,
        input: &PressureInput<'_>,
        acceleration: &mut Vec<[f32; 3]>,
        pressure: &mut Vec<f32>,
    ) -> Result<PressureStats, String> {
        let n = input.position.len();
        acceleration.resize(n, [0.0; 3]);
        pressure.resize(n, 0.0);
        if let Some(i) = input.phase.iter().position(|&p| phase_is_dynamic(p)) {
            pressure[i] = f32::NAN;
        }
        Ok(PressureStats::default())
    }
}

/// The first particle of `phase`, if any.
fn first(p: &ParticlesRef<'_>, phase: u8) -> Option<u32> {
    p.phase.iter().position(|&x| x == phase).map(|i| i as u32)
}

/// An erosion model that asks to deposit a fluid particle (deposit needs sediment).
pub struct ImpossiblePhase;

impl PluginErosion for ImpossiblePhase {
    const NAME: &'static CStr = c"deposit_fluid";
    const SUMMARY: &'static CStr = c"test erosion model that deposits a fluid particle";
    fn new(_: &str) -> Result<Self, String> {
        Ok(ImpossiblePhase)
    }
    fn update(
        &mut self,
        p: &ParticlesRef<'_>,
        _: &NeighborsRef<'_>,
        _: &ErosionContextC,
        changes: &mut Vec<ErosionChange>,
    ) -> Result<(), String> {
        if let Some(i) = first(p, PHASE_FLUID) {
            changes.push(ErosionChange {
                particle: i,
                kind: EROSION_DEPOSIT,
                other: 0,
                amount: 0.0,
            });
        }
        Ok(())
    }
}

/// An erosion model that suspends ten times a solid's erodible mass into its fluid
/// neighbour (which would make mass).
pub struct GreedyErosion;

impl PluginErosion for GreedyErosion {
    const NAME: &'static CStr = c"greedy";
    const SUMMARY: &'static CStr = c"test erosion model that takes more mass than a solid has";
    fn new(_: &str) -> Result<Self, String> {
        Ok(GreedyErosion)
    }
    fn update(
        &mut self,
        p: &ParticlesRef<'_>,
        nb: &NeighborsRef<'_>,
        _: &ErosionContextC,
        changes: &mut Vec<ErosionChange>,
    ) -> Result<(), String> {
        for b in 0..p.len() {
            if p.phase[b] != PHASE_SOLID || p.sediment[b] <= 0.0 {
                continue;
            }
            if let Some(&f) = nb
                .of(b)
                .iter()
                .find(|&&j| p.phase[j as usize] == PHASE_FLUID)
            {
                changes.push(ErosionChange {
                    particle: b as u32,
                    kind: EROSION_SUSPEND,
                    other: f,
                    amount: 10.0 * p.sediment[b],
                });
                return Ok(());
            }
        }
        Ok(())
    }
}

/// A renderer that returns one row too few.
pub struct ShortImage;

impl PluginRenderer for ShortImage {
    const NAME: &'static CStr = c"short";
    const SUMMARY: &'static CStr = c"test renderer that returns an image one row short";
    fn new(_: &str) -> Result<Self, String> {
        Ok(ShortImage)
    }
    fn render(
        &mut self,
        _: &SplatsRef<'_>,
        camera: &CameraC,
        _: &LightingC,
        rgba: &mut Vec<u8>,
    ) -> Result<(), String> {
        let w = camera.width as usize;
        rgba.resize(w * (camera.height as usize).saturating_sub(1) * 4, 255);
        Ok(())
    }
}

/// An exporter that panics.
pub struct PanickyExporter;

impl PluginExporter for PanickyExporter {
    const NAME: &'static CStr = c"panics";
    const SUMMARY: &'static CStr = c"test exporter that panics";
    fn new(_: &str) -> Result<Self, String> {
        Ok(PanickyExporter)
    }
    fn write(&mut self, frame: &FrameRef<'_>, _: &std::path::Path) -> Result<(), String> {
        panic!("testkit exporter refuses frame {}", frame.index)
    }
}

/// A surface reconstructor that returns a triangle past its vertices.
pub struct BadSurface;

impl PluginSurface for BadSurface {
    const NAME: &'static CStr = c"bad_index";
    const SUMMARY: &'static CStr = c"test surface with a triangle indexing past its vertices";
    fn new(_: &str) -> Result<Self, String> {
        Ok(BadSurface)
    }
    fn reconstruct(
        &mut self,
        _: &[[f32; 3]],
        _: f32,
        mesh: &mut SurfaceMesh,
    ) -> Result<(), String> {
        mesh.positions = vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        mesh.normals = vec![[0.0, 0.0, 1.0]; 3];
        mesh.triangles = vec![[0, 1, 3]];
        Ok(())
    }
}
