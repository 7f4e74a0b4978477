//! `shear_threshold`: solid wears away grain by grain under shear above a critical stress.
//!
//! Each exposed solid particle spends its erodible mass at E(τ)·A (E from the erosion law);
//! when none is left it detaches whole and becomes a `Sediment` grain that the fluid carries.
//! No mass changes hands, so total mass is conserved exactly.

use super::erode::{detach, erosion_pass, spends_all};
use super::params::ShearThresholdParams;
use super::scratch::Scratch;
use spherode_core::{ErosionContext, ErosionLaw, ErosionModel, ErosionStats, Neighborhoods, World};
use std::sync::{Arc, Mutex};

/// The `shear_threshold` model.
pub struct ShearThreshold {
    params: ShearThresholdParams,
    law: Arc<dyn ErosionLaw>,
    scratch: Mutex<Scratch>,
}

impl ShearThreshold {
    /// A model with these (validated) parameters.
    pub fn new(params: ShearThresholdParams) -> spherode_core::Result<Self> {
        params.validate()?;
        Ok(ShearThreshold {
            params,
            law: super::laws::default_law(),
            scratch: Mutex::new(Scratch::default()),
        })
    }

    /// A model with these (validated) parameters that erodes by `law`.
    pub fn with_law(
        params: ShearThresholdParams,
        law: Arc<dyn ErosionLaw>,
    ) -> spherode_core::Result<Self> {
        let mut model = Self::new(params)?;
        model.law = law;
        Ok(model)
    }

    /// The parameters in force.
    pub fn params(&self) -> &ShearThresholdParams {
        &self.params
    }

    /// The erosion law the model erodes by (a device backend runs its WGSL).
    pub fn law(&self) -> &Arc<dyn ErosionLaw> {
        &self.law
    }
}

impl ErosionModel for ShearThreshold {
    fn name(&self) -> &str {
        "shear_threshold"
    }

    fn update(
        &self,
        world: &mut World,
        neighbors: &Neighborhoods,
        ctx: &ErosionContext,
        dt: f32,
    ) -> ErosionStats {
        let mut guard = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let s = &mut *guard;
        let p = &mut world.particles;
        s.prepare(p.len());
        erosion_pass(p, neighbors, ctx, dt, &self.params, self.law.as_ref(), s);
        let mut stats = ErosionStats::default();
        for b in 0..p.len() {
            let spent = s.spent[b];
            if spent <= 0.0 {
                continue;
            }
            let left = p.sediment[b];
            if spends_all(spent, left) {
                stats.eroded_mass += p.mass[b] as f64;
                stats.detached += 1;
                detach(p, b);
            } else {
                p.sediment[b] = left - spent;
            }
        }
        stats
    }

    fn set_law(&mut self, law: Arc<dyn ErosionLaw>) -> bool {
        self.law = law;
        true
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}
