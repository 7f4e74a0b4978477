//! How a detached grain moves through the water: the numbers of the drag law, resolved once.
//!
//! A `Sediment` particle is a parcel of the solid's grains (volume mass/ρs). It takes no part
//! in the fluid's density or pressure; it feels gravity less the buoyancy of the water it is
//! immersed in, and relaxes toward the water's local velocity with a drag whose time constant
//! τp is chosen so that in still water it sinks at exactly the Ferguson & Church (2004)
//! settling speed w_s of its grain diameter: a = g (1 − φ ρ/ρs) + φ (u − v)/τp with
//! τp = w_s / (|g| (1 − ρ/ρs)) and φ the immersion (1 under water, 0 in air).

use crate::erosion::{laws::ferguson_church, scene_material};
use spherode_core::{Error, Pipeline, Result};

/// The drag law of sediment grains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrainSettling {
    /// Terminal settling speed w_s in still water (m/s), Ferguson–Church.
    pub settling_speed: f32,
    /// Drag relaxation time τp (s): how fast a grain takes up the water's velocity.
    pub relaxation_time: f32,
    /// ρ/ρs: the share of its weight buoyancy carries under water.
    pub buoyancy: f32,
    /// Distance (m) at which a grain rests on a static particle (the bed, a wall).
    pub contact: f32,
    /// Coulomb friction coefficient of a grain sliding on the bed.
    pub friction: f32,
}

/// Grain–bed friction: the tangent of a wet sand's angle of repose (about 32°).
pub const BED_FRICTION: f32 = 0.6;

impl GrainSettling {
    /// The drag law for the scene's solid material in the pipeline's fluid. A material no
    /// denser than the fluid is refused when the pipeline erodes (its grains would float).
    pub fn resolve(p: &Pipeline) -> Result<GrainSettling> {
        let m = scene_material(p)?;
        let sph = &p.sph;
        let rho = sph.rest_density;
        if p.erosion.is_some() && m.density <= rho {
            return Err(Error::Invalid(format!(
                "scene.solids[..].material.density ({} kg/m³) must exceed sph.rest_density ({rho} \
                 kg/m³): eroded grains sink through the water",
                m.density
            )));
        }
        // Without gravity nothing settles, but the drag still needs its time constant: take
        // it at standard gravity.
        let g = if sph.gravity.length() > 0.0 {
            sph.gravity.length()
        } else {
            9.81
        };
        let nu = sph.viscosity / rho;
        let w_g = ferguson_church(m.grain_diameter, m.density, rho, nu, g);
        let lift = (1.0 - rho / m.density).max(0.0);
        let relaxation_time = if lift > 0.0 { w_g / (g * lift) } else { 0.0 };
        let settling_speed = if sph.gravity.length() > 0.0 { w_g } else { 0.0 };
        Ok(GrainSettling {
            settling_speed,
            relaxation_time,
            buoyancy: (rho / m.density).min(1.0),
            contact: p.scene.spacing,
            friction: BED_FRICTION,
        })
    }
}
