//! The world a run starts from.

use crate::{Error, Result};
use spherode_core::World;
use spherode_sph::SphSetup;

/// Builds the initial world: solids sampled from their meshes, fluid blocks, walls.
///
/// Every command that simulates starts here, so a comparison or a benchmark runs the very
/// scene `spherode run` would.
pub fn initial_world(setup: &SphSetup) -> Result<World> {
    let p = &setup.pipeline;
    let mut solids = Vec::with_capacity(p.scene.solids.len());
    for (i, spec) in p.scene.solids.iter().enumerate() {
        let cloud =
            spherode_sampling::place_solid(spec, p.scene.spacing, p.seed.wrapping_add(i as u64))
                .map_err(|source| Error::Solid {
                    index: i,
                    mesh: spec.mesh.clone(),
                    source,
                })?;
        solids.push(cloud);
    }
    Ok(spherode_sph::build_world(setup, &solids)?)
}
