//! Lending the host's arrays to a plugin: `Vec3A` packed into `[f32; 3]` (a plugin must not
//! see padding), phases as codes, plain `f32`/`u32` arrays by pointer, CSR lists as they are.

use super::call::plugin_error;
use crate::error::Result;
use crate::neighborhoods::Neighborhoods;
use crate::particles::{Particles, Phase};
use glam::Vec3A;
use spherode_plugin_abi::{NeighborsView, ParticlesView};
use std::path::Path;

/// `src` as packed triples in `dst` (cleared first, its capacity kept).
pub(crate) fn pack(src: &[Vec3A], dst: &mut Vec<[f32; 3]>) {
    dst.clear();
    dst.extend(src.iter().map(|v| v.to_array()));
}

/// Phase codes of `src` in `dst`.
pub(crate) fn phase_codes(src: &[Phase], dst: &mut Vec<u8>) {
    dst.clear();
    dst.extend(src.iter().map(|p| p.code()));
}

/// True when every component is finite.
pub(crate) fn finite3(v: &[f32; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The packed copies of a [`Particles`]' vector arrays, kept between calls so a step
/// allocates nothing once sizes settle.
#[derive(Debug, Default)]
pub(crate) struct PackedParticles {
    position: Vec<[f32; 3]>,
    velocity: Vec<[f32; 3]>,
    acceleration: Vec<[f32; 3]>,
    traction: Vec<[f32; 3]>,
    phase: Vec<u8>,
}

impl PackedParticles {
    /// Packs `p` and returns the view of it; valid while `self` and `p` are neither moved nor
    /// changed. Refuses a `Particles` whose arrays differ in length (its pointers would lie).
    pub(crate) fn view(
        &mut self,
        p: &Particles,
        path: &Path,
        stage: &str,
    ) -> Result<ParticlesView> {
        let n = p.len();
        let lens = [
            p.velocity.len(),
            p.acceleration.len(),
            p.density.len(),
            p.pressure.len(),
            p.mass.len(),
            p.phase.len(),
            p.psi.len(),
            p.traction.len(),
            p.sediment.len(),
            p.id.len(),
        ];
        if lens.iter().any(|&l| l != n) {
            return Err(plugin_error(
                path,
                format!("{stage}: the particle arrays differ in length ({n} positions, {lens:?})"),
            ));
        }
        pack(&p.position, &mut self.position);
        pack(&p.velocity, &mut self.velocity);
        pack(&p.acceleration, &mut self.acceleration);
        pack(&p.traction, &mut self.traction);
        phase_codes(&p.phase, &mut self.phase);
        Ok(ParticlesView {
            n,
            position: self.position.as_ptr(),
            velocity: self.velocity.as_ptr(),
            acceleration: self.acceleration.as_ptr(),
            density: p.density.as_ptr(),
            pressure: p.pressure.as_ptr(),
            mass: p.mass.as_ptr(),
            phase: self.phase.as_ptr(),
            psi: p.psi.as_ptr(),
            traction: self.traction.as_ptr(),
            sediment: p.sediment.as_ptr(),
            id: p.id.as_ptr(),
        })
    }
}

/// The view of `nb`, after checking it spans `n` particles and its indices (so a plugin
/// indexing with them stays in bounds).
pub(crate) fn neighbors_view(
    nb: &Neighborhoods,
    n: usize,
    path: &Path,
    stage: &str,
) -> Result<NeighborsView> {
    let ok = nb.offsets.len() == n + 1
        && nb.offsets.first() == Some(&0)
        && nb.offsets[n] as usize == nb.indices.len()
        && nb.offsets.windows(2).all(|w| w[0] <= w[1])
        && nb.indices.iter().all(|&j| (j as usize) < n);
    if !ok {
        return Err(plugin_error(
            path,
            format!("{stage}: the neighbour lists do not cover the {n} particles"),
        ));
    }
    // The ABI promises ascending lists; a solver that keeps its own in cell order must not
    // hand them to a plugin.
    if let Some(i) = (0..n).find(|&i| !nb.of(i).is_sorted()) {
        return Err(plugin_error(
            path,
            format!("{stage}: particle {i}'s neighbour list is not ascending, as the plugin ABI promises"),
        ));
    }
    Ok(NeighborsView {
        n,
        offsets: nb.offsets.as_ptr(),
        indices: nb.indices.as_ptr(),
        n_indices: nb.indices.len(),
    })
}
