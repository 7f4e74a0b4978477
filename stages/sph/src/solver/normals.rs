//! Colour-field normals n_i = Σ_j V_j ∇W(x_i − x_j) over fluid neighbours j, for outputs:
//! renderers shade and colour the fluid's surface by them. Only surface tension needs them
//! inside a step, so without it the force loop leaves them out and they are computed here,
//! once per frame, instead of once per pair of every step (`CpuSolver::sync`).

use super::config::Config;
use super::density::Aux;
use super::mirror::for_each_image;
use crate::kernels::SphKernel;
use glam::Vec3A;
use rayon::prelude::*;
use spherode_core::{Neighborhoods, Particles, Phase};

/// Writes the normal of every fluid particle from the lists `nb` and the volumes in `aux`
/// (those of the last evaluation) at the particles' current positions, with the images of
/// the clamp faces as the force loop adds them. Other particles keep theirs (a solid's is
/// its surface's).
pub(crate) fn normals_pass<S: SphKernel>(
    ks: &S,
    nb: &Neighborhoods,
    p: &mut Particles,
    cfg: &Config,
    aux: &[Aux],
) {
    let (pos, phase) = (&p.position, &p.phase);
    p.normal
        .par_iter_mut()
        .with_min_len(256)
        .enumerate()
        .for_each(|(i, n)| {
            if phase[i] != Phase::Fluid {
                return;
            }
            let xi = pos[i];
            let mut sum = Vec3A::ZERO;
            for &j in nb.of(i) {
                let j = j as usize;
                if phase[j] != Phase::Fluid {
                    continue;
                }
                let d = xi - pos[j];
                sum += ks.grad(d, d.length()) * aux[j].vol;
            }
            if let Some(near) = cfg.mirrors.and_then(|m| m.near(xi)) {
                for &j in nb.of(i) {
                    let j = j as usize;
                    if phase[j] == Phase::Fluid {
                        for_each_image(&near, pos[j], Vec3A::ZERO, |xm, _| {
                            let d = xi - xm;
                            let r = d.length();
                            if r > 0.0 && r < cfg.h {
                                sum += ks.grad(d, r) * aux[j].vol;
                            }
                        });
                    }
                }
            }
            *n = sum;
        });
}
