//! Builds the world at t = 0 from a pipeline: fluid blocks on a jittered lattice, the
//! domain's wall particles, and the sampled solids; then the walls' volume weights ψ.

use crate::kernels::KernelImpl;
use glam::{Vec3, Vec3A};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use spherode_core::pipeline::{validate_physics, BoundaryKind};
use spherode_core::{Aabb, Error, Particles, Phase, Pipeline, PointCloud, Result, World};
use std::collections::HashSet;

/// The world a pipeline starts from. `solids[i]` is the point cloud of
/// `p.scene.solids[i]`, already in world space; its particles are `Phase::Solid` with mass
/// `material.density·spacing³` and erodible mass `mass·erodible_fraction` (in `sediment`).
pub fn build_world(p: &Pipeline, solids: &[PointCloud]) -> Result<World> {
    validate_physics(p)?;
    if solids.len() != p.scene.solids.len() {
        return Err(Error::Input(format!(
            "build_world got {} solid point clouds for {} scene.solids",
            solids.len(),
            p.scene.solids.len()
        )));
    }
    let s = p.scene.spacing;
    let rho0 = p.sph.rest_density;
    let mut particles = Particles::default();
    let solid_cells = solid_cells(solids, s);
    let mut rng = Pcg64::seed_from_u64(p.seed);
    for block in &p.scene.fluid {
        let n = lattice_counts(block.min, block.max, s);
        for k in 0..n[2] {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    let base = block.min + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * s;
                    let jitter = if block.jitter > 0.0 {
                        Vec3::new(
                            rng.random_range(-0.5..0.5),
                            rng.random_range(-0.5..0.5),
                            rng.random_range(-0.5..0.5),
                        ) * (block.jitter * s)
                    } else {
                        Vec3::ZERO
                    };
                    let x = base + jitter;
                    if near_solid(&solid_cells, solids, x, s) {
                        continue;
                    }
                    particles.push(
                        x.into(),
                        block.velocity.into(),
                        rho0 * s * s * s,
                        Phase::Fluid,
                    );
                }
            }
        }
    }
    for (cloud, spec) in solids.iter().zip(&p.scene.solids) {
        let m = spec.material.density * s * s * s;
        for (i, &x) in cloud.positions.iter().enumerate() {
            particles.push(x.into(), Vec3A::ZERO, m, Phase::Solid);
            let last = particles.len() - 1;
            particles.sediment[last] = m * spec.material.erodible_fraction.clamp(0.0, 1.0);
            if let Some(n) = cloud.normals.get(i) {
                particles.normal[last] = (*n).into();
            }
        }
    }
    let h = p.sph.support_ratio * s;
    let k = KernelImpl::builtin_or_poly6(&p.sph.kernels.density, h);
    if p.sph.boundary.kind == BoundaryKind::Particles {
        let layers = p.sph.boundary.layers;
        let gap = wall_gap(&k, s, layers);
        push_walls(
            &mut particles,
            &p.scene.domain,
            s,
            gap,
            layers,
            p.sph.boundary.open_top,
        );
    }
    crate::solver::compute_psi(&k, &mut particles, h, rho0);
    Ok(World {
        particles,
        time: 0.0,
        step: 0,
        dt: p.sph.time_step.dt,
        domain: Some(p.scene.domain),
        spacing: s,
    })
}

/// Lattice points per axis that fit in [min, max] at spacing s (at least one).
fn lattice_counts(min: Vec3, max: Vec3, s: f32) -> [u32; 3] {
    let n = ((max - min) / s + 1e-3).floor().max(Vec3::ONE);
    [n.x as u32, n.y as u32, n.z as u32]
}

/// Layers of wall particles at the spacing just outside the domain faces, top left open when
/// asked. The innermost layer sits `gap` from the fluid lattice's outermost layer (which is
/// half a spacing inside the face).
fn push_walls(p: &mut Particles, d: &Aabb, s: f32, gap: f32, layers: u32, open_top: bool) {
    let n = lattice_counts(d.min, d.max, s).map(|x| x as i64);
    let l = layers as i64;
    // Lattice index → coordinate: inside as the fluid lattice; outside shifted by the gap.
    let coord = |i: i64, n: i64, lo: f32| {
        let base = lo + (i as f32 + 0.5) * s;
        if i < 0 {
            base - (gap - s)
        } else if i >= n {
            base + (gap - s)
        } else {
            base
        }
    };
    for k in -l..n[2] + l {
        for j in -l..n[1] + l {
            for i in -l..n[0] + l {
                let outside = i < 0 || i >= n[0] || j < 0 || k < 0 || k >= n[2] || j >= n[1];
                if !outside || (open_top && j >= n[1]) {
                    continue;
                }
                let x = Vec3::new(
                    coord(i, n[0], d.min.x),
                    coord(j, n[1], d.min.y),
                    coord(k, n[2], d.min.z),
                );
                p.push(x.into(), Vec3A::ZERO, 0.0, Phase::Boundary);
            }
        }
    }
}

/// The distance between the outermost fluid layer and a wall of `layers` lattice planes at
/// which fluid at rest has its interior density under Akinci's ψ weighting.
///
/// Akinci's ψ_b = ρ0/Σ_k W_bk over-weights a flat wall (its particles see static neighbors on
/// one side only), so fluid one spacing from it starts several percent over-dense and is
/// kicked off the wall. Solving, on the lattice, Σ_fluid W + Σ_b ψ_b W = Σ_full W for the
/// gap puts the walls where the fluid is at rest from the first step. Falls back to one
/// spacing if no gap in [s/2, h] balances.
fn wall_gap(k: &KernelImpl, s: f32, layers: u32) -> f32 {
    use crate::kernels::SphKernel;
    let h = k.radius();
    let m = (h / s).ceil() as i32 + 1;
    let w = |x: f32, y: f32, z: f32| {
        let r2 = x * x + y * y + z * z;
        k.w(r2.sqrt(), r2) as f64
    };
    // Sum over one lattice plane at normal offset z.
    let plane = |z: f32| -> f64 {
        let mut t = 0.0;
        for i in -m..=m {
            for j in -m..=m {
                t += w(i as f32 * s, j as f32 * s, z);
            }
        }
        t
    };
    // In units of ρ0: a fluid particle weighs s³ W, a wall particle V_b W with V_b = 1/Σ W.
    let vol = (s as f64).powi(3);
    let full: f64 = vol * (-m..=m).map(|l| plane(l as f32 * s)).sum::<f64>();
    let half: f64 = vol * (0..=m).map(|l| plane(l as f32 * s)).sum::<f64>();
    let layers = layers.max(1) as usize;
    let psi: Vec<f64> = (0..layers)
        .map(|a| {
            1.0 / (0..layers)
                .map(|b| plane((a as f32 - b as f32).abs() * s))
                .sum::<f64>()
        })
        .collect();
    let density = |gap: f32| {
        half + (0..layers)
            .map(|a| psi[a] * plane(gap + a as f32 * s))
            .sum::<f64>()
    };
    let (mut lo, mut hi) = (0.5 * s, h);
    if !(density(lo) >= full && density(hi) <= full) {
        return s;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if density(mid) > full {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

type Cell = (i64, i64, i64);

fn cell_of(x: Vec3, s: f32) -> Cell {
    let c = (x / s).floor();
    (c.x as i64, c.y as i64, c.z as i64)
}

fn solid_cells(solids: &[PointCloud], s: f32) -> HashSet<Cell> {
    solids
        .iter()
        .flat_map(|c| c.positions.iter())
        .map(|&x| cell_of(x, s))
        .collect()
}

/// True when a solid point lies within one spacing of `x` (fluid there would overlap the
/// solid). Set-up only: the cell set is a coarse filter before the exact distance test.
fn near_solid(cells: &HashSet<Cell>, solids: &[PointCloud], x: Vec3, s: f32) -> bool {
    if cells.is_empty() {
        return false;
    }
    let (cx, cy, cz) = cell_of(x, s);
    let mut any = false;
    for dz in -1..=1 {
        for dy in -1..=1 {
            for dx in -1..=1 {
                any |= cells.contains(&(cx + dx, cy + dy, cz + dz));
            }
        }
    }
    any && solids
        .iter()
        .flat_map(|c| c.positions.iter())
        .any(|&q| q.distance_squared(x) < s * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use spherode_core::pipeline::FluidBlock;

    #[test]
    fn block_and_walls_have_the_expected_counts() {
        let mut p = Pipeline::default();
        p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::splat(0.1));
        p.scene.spacing = 0.01;
        p.scene.fluid = vec![FluidBlock {
            min: Vec3::ZERO,
            max: Vec3::new(0.05, 0.05, 0.1),
            ..Default::default()
        }];
        p.sph.boundary.layers = 2;
        p.sph.boundary.open_top = true;
        let w = build_world(&p, &[]).unwrap();
        assert_eq!(w.particles.count(Phase::Fluid), 5 * 5 * 10);
        // Open-top box: 14×14 footprint below y = 0.1, minus the 10×10 inside, over 12 rows.
        assert_eq!(
            w.particles.count(Phase::Boundary),
            14 * 14 * 12 - 10 * 10 * 10
        );
        let m = w.particles.mass[0];
        assert!((m - 1000.0 * 1e-6).abs() < 1e-9);
        let psi = w.particles.psi[w.particles.len() - 1];
        assert!(psi > 0.0 && psi.is_finite());
    }

    #[test]
    fn wall_gap_balances_the_density() {
        let s = 0.01;
        let k = KernelImpl::builtin_or_poly6("cubic_spline", 2.0 * s);
        let g = wall_gap(&k, s, 1);
        assert!(g > s && g < 1.5 * s, "{g}");
    }

    #[test]
    fn solids_carry_material_mass_and_push_fluid_aside() {
        let mut p = Pipeline::default();
        p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::splat(0.1));
        p.scene.spacing = 0.01;
        p.scene.fluid = vec![FluidBlock {
            min: Vec3::ZERO,
            max: Vec3::splat(0.1),
            ..Default::default()
        }];
        p.scene.solids = vec![spherode_core::pipeline::SolidSpec {
            mesh: "x.obj".into(),
            ..Default::default()
        }];
        let cloud = PointCloud {
            positions: vec![Vec3::splat(0.05)],
            normals: vec![Vec3::Y],
            colors: None,
        };
        let w = build_world(&p, &[cloud]).unwrap();
        assert_eq!(w.particles.count(Phase::Solid), 1);
        assert!(w.particles.count(Phase::Fluid) < 1000);
        let i = w
            .particles
            .phase
            .iter()
            .position(|&ph| ph == Phase::Solid)
            .unwrap();
        assert!((w.particles.mass[i] - 1600.0 * 1e-6).abs() < 1e-9);
        assert_eq!(w.particles.sediment[i], w.particles.mass[i]);
        assert!(build_world(&p, &[]).is_err());
    }
}
