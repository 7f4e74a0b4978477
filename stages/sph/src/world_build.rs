//! Builds the world at t = 0 from a resolved set-up: fluid blocks on a jittered lattice
//! (columns at rest already compressed as hydrostatics asks), the domain's wall particles,
//! and the sampled solids; then the walls' volume weights ψ, all with the set-up's own
//! density kernel.

use crate::kernels::{KernelImpl, SphKernel};
use crate::setup::SphSetup;
use glam::{Vec3, Vec3A};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use spherode_core::pipeline::{BoundaryKind, FluidBlock};
use spherode_core::{Aabb, EquationOfState, Error, Particles, Phase, PointCloud, Result, World};
use std::collections::HashSet;

/// The world a set-up starts from. `solids[i]` is the point cloud of
/// `scene.solids[i]`, already in world space; its particles are `Phase::Solid` with mass
/// `material.density` times the particle volume and erodible mass `mass·erodible_fraction`
/// (in `sediment`).
pub fn build_world(setup: &SphSetup, solids: &[PointCloud]) -> Result<World> {
    let p = &setup.pipeline;
    if solids.len() != p.scene.solids.len() {
        return Err(Error::Input(format!(
            "build_world got {} solid point clouds for {} scene.solids",
            solids.len(),
            p.scene.solids.len()
        )));
    }
    let s = p.scene.spacing;
    let rho0 = p.sph.rest_density;
    let volume = setup.particle_volume;
    let mut particles = Particles::default();
    // The density each fluid particle should start at (the EOS density of its depth).
    let mut targets: Vec<f32> = Vec::new();
    let solid_cells = solid_cells(solids, s);
    let mut rng = Pcg64::seed_from_u64(p.seed);
    for block in &p.scene.fluid {
        let n = lattice_counts(block.min, block.max, s);
        let column = HydrostaticColumn::new(setup, block);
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
                    let mut x = base + jitter;
                    x.y = column.height_of(x.y);
                    if near_solid(&solid_cells, solids, x, s) {
                        continue;
                    }
                    particles.push(x.into(), block.velocity.into(), rho0 * volume, Phase::Fluid);
                    targets.push(column.density_of(base.y));
                }
            }
        }
    }
    for (cloud, spec) in solids.iter().zip(&p.scene.solids) {
        let m = spec.material.density * volume;
        let depth = crate::solid_depth::depth_below_surface(&cloud.positions, s);
        for (i, &x) in cloud.positions.iter().enumerate() {
            particles.push(x.into(), Vec3A::ZERO, m, Phase::Solid);
            let last = particles.len() - 1;
            particles.sediment[last] = m * spec.material.erodible_fraction.clamp(0.0, 1.0);
            particles.depth[last] = depth[i];
            if let Some(n) = cloud.normals.get(i) {
                particles.normal[last] = (*n).into();
            }
        }
    }
    let k = &setup.kernels.density.kernel;
    if p.sph.boundary.kind == BoundaryKind::Particles {
        push_walls(
            &mut particles,
            &p.scene.domain,
            s,
            setup.walls.gap,
            p.sph.boundary.layers,
            p.sph.boundary.open_top,
        );
    }
    crate::solver::compute_psi(k, &mut particles, setup.radius(), rho0, setup.walls.weight);
    relieve_overcompression(k, setup.radius(), &mut particles, &targets);
    Ok(World {
        particles,
        time: 0.0,
        step: 0,
        dt: setup.time_step.dt,
        domain: Some(p.scene.domain),
        spacing: s,
    })
}

/// A fluid block at rest on the floor under gravity, placed in hydrostatic equilibrium.
///
/// A lattice of uniform density under gravity is not at rest: its lower layers must
/// compress until the pressure carries the weight above them, and without damping that
/// fall rings for ever. The pressure at a material point is the weight above it,
/// p = ρ0 g (H − y0) in the block's uncompressed coordinate y0, whatever the compression;
/// the EOS gives the density ρ(p) there, and the layer sits at y = ∫ ρ0/ρ dy0 above the
/// block's floor, so the summed density is the EOS density of its depth from the first step
/// (what DualSPHysics does by setting each particle's density from the EOS at its depth).
struct HydrostaticColumn<'a> {
    /// Placed heights above the floor of the uncompressed heights 0, dy, 2dy, …
    table: Vec<f32>,
    floor: f32,
    dy: f32,
    eos: &'a dyn EquationOfState,
    rho0: f32,
    g: f32,
    /// The block's top (m): the free surface.
    top: f32,
}

impl<'a> HydrostaticColumn<'a> {
    const STEPS: usize = 512;

    fn new(setup: &'a SphSetup, block: &FluidBlock) -> HydrostaticColumn<'a> {
        let sph = &setup.pipeline.sph;
        let g = -sph.gravity.y;
        let floor = block.min.y;
        let on_floor = floor <= setup.pipeline.scene.domain.min.y + 0.5 * setup.spacing;
        let vertical = sph.gravity.x == 0.0 && sph.gravity.z == 0.0;
        // An implicit pressure solver holds every particle at ρ0: nothing to compress.
        let weakly_compressible = !setup.pressure_solver.implicit();
        let at_rest =
            block.velocity == Vec3::ZERO && g > 0.0 && vertical && on_floor && weakly_compressible;
        let height = block.max.y - block.min.y;
        if !at_rest || height <= 0.0 {
            return HydrostaticColumn {
                table: Vec::new(),
                floor,
                dy: 1.0,
                eos: setup.eos.as_ref(),
                rho0: sph.rest_density,
                g,
                top: block.max.y,
            };
        }
        let rho0 = sph.rest_density;
        let dy = height / Self::STEPS as f32;
        let density_at = |y0: f32| {
            let p = rho0 * g * (height - y0).max(0.0);
            eos_density(setup.eos.as_ref(), p, rho0)
        };
        let mut table = Vec::with_capacity(Self::STEPS + 1);
        let mut y = 0.0f64;
        table.push(0.0);
        for i in 0..Self::STEPS {
            // Midpoint rule on ∫ ρ0/ρ(y0) dy0.
            let mid = (i as f32 + 0.5) * dy;
            y += (dy * rho0 / density_at(mid)) as f64;
            table.push(y as f32);
        }
        HydrostaticColumn {
            table,
            floor,
            dy,
            eos: setup.eos.as_ref(),
            rho0,
            g,
            top: block.max.y,
        }
    }

    /// The EOS density at uncompressed height `y0` (ρ0 for a block not at rest).
    fn density_of(&self, y0: f32) -> f32 {
        if self.table.is_empty() {
            return self.rho0;
        }
        let p = self.rho0 * self.g * (self.top - y0).max(0.0);
        eos_density(self.eos, p, self.rho0)
    }

    /// Where the particle of uncompressed height `y0` sits.
    fn height_of(&self, y0: f32) -> f32 {
        if self.table.is_empty() {
            return y0;
        }
        let u = ((y0 - self.floor) / self.dy).clamp(0.0, Self::STEPS as f32);
        let i = (u.floor() as usize).min(Self::STEPS - 1);
        let f = u - i as f32;
        self.floor + self.table[i] * (1.0 - f) + self.table[i + 1] * f
    }
}

/// Lightens the fluid particles that start denser than their target: fluid packed into a
/// corner of the walls, or against a solid, sums more wall weight than a flat wall gives, and
/// that stored compression would be released as kinetic energy the scene never had. Only
/// ever lightens (a particle at the free surface is under-dense by nature and stays so), and
/// only changes the particle's own density (the summation weighs neighbours by count).
fn relieve_overcompression(k: &KernelImpl, radius: f32, p: &mut Particles, targets: &[f32]) {
    let mut grid = crate::neighbors::SortedGrid::default();
    let mut nb = spherode_core::Neighborhoods::default();
    let phase = &p.phase;
    grid.find_where(&p.position, radius, &|i| i < targets.len(), &mut nb);
    for (i, &target) in targets.iter().enumerate() {
        let (mut fluid, mut wall) = (0.0f32, 0.0f32);
        for &j in nb.of(i) {
            let j = j as usize;
            let r2 = (p.position[i] - p.position[j]).length_squared();
            let w = k.w(r2.sqrt(), r2);
            if phase[j].is_dynamic() {
                fluid += w;
            } else {
                wall += p.psi[j] * w;
            }
        }
        let m = p.mass[i];
        if m * fluid + wall > target && fluid > 0.0 {
            // Never below half: a particle that light would be flung, and no wall corner
            // doubles the density.
            let lighter = (target - wall) / fluid;
            p.mass[i] = lighter.clamp(0.5 * m, m);
        }
    }
}

/// The density at which `eos` gives pressure `p` (bisection on the monotone law; ρ0 for
/// p ≤ 0).
fn eos_density(eos: &dyn EquationOfState, p: f32, rho0: f32) -> f32 {
    if p <= 0.0 {
        return rho0;
    }
    let (mut lo, mut hi) = (rho0, 2.0 * rho0);
    if eos.pressure(hi, rho0) < p {
        return hi;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if eos.pressure(mid, rho0) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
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
                // The wall's inward normal (summed over the faces an edge or corner joins),
                // which the renderers shade a wall particle by.
                let face = |i: i64, n: i64| {
                    if i < 0 {
                        1.0
                    } else if i >= n {
                        -1.0
                    } else {
                        0.0
                    }
                };
                let normal = Vec3A::new(face(i, n[0]), face(j, n[1]), face(k, n[2]));
                let last = p.len() - 1;
                p.normal[last] = normal.normalize_or_zero();
            }
        }
    }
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
    use spherode_core::{Pipeline, Registry};

    fn setup(p: &Pipeline) -> SphSetup {
        let mut reg = Registry::new();
        crate::register_builtin(&mut reg);
        SphSetup::resolve(p, &reg).unwrap()
    }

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
        let setup = setup(&p);
        let w = build_world(&setup, &[]).unwrap();
        assert_eq!(w.particles.count(Phase::Fluid), 5 * 5 * 10);
        // Open-top box: 14×14 footprint below y = 0.1, minus the 10×10 inside, over 12 rows.
        assert_eq!(
            w.particles.count(Phase::Boundary),
            14 * 14 * 12 - 10 * 10 * 10
        );
        // Lattice mass, lightened (never below half) where walls meet at the corners.
        let m0 = 1000.0 * setup.particle_volume;
        let interior = (0..w.particles.len())
            .filter(|&i| w.particles.phase[i] == Phase::Fluid)
            .filter(|&i| (w.particles.mass[i] - m0).abs() < 1e-9)
            .count();
        assert!(interior > 0);
        assert!(w
            .particles
            .mass
            .iter()
            .zip(&w.particles.phase)
            .all(|(&m, &ph)| ph != Phase::Fluid || (m <= m0 && m >= 0.5 * m0)));
        let psi = w.particles.psi[w.particles.len() - 1];
        assert!(psi > 0.0 && psi.is_finite());
    }

    /// A column at rest is compressed as the EOS asks: each layer sits lower than on the
    /// uniform lattice, more so near the floor, and the compression is below a percent.
    #[test]
    fn a_column_at_rest_starts_hydrostatically_compressed() {
        let mut p = Pipeline::default();
        p.scene.domain = Aabb::new(Vec3::ZERO, Vec3::new(0.05, 0.3, 0.05));
        p.scene.spacing = 0.01;
        p.scene.fluid = vec![FluidBlock {
            min: Vec3::ZERO,
            max: Vec3::new(0.05, 0.2, 0.05),
            ..Default::default()
        }];
        let w = build_world(&setup(&p), &[]).unwrap();
        let mut ys: Vec<f32> = (0..w.particles.len())
            .filter(|&i| w.particles.phase[i] == Phase::Fluid)
            .map(|i| w.particles.position[i].y)
            .collect();
        ys.sort_by(f32::total_cmp);
        ys.dedup();
        assert_eq!(ys.len(), 20);
        let gaps: Vec<f32> = ys.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(
            gaps.windows(2).all(|g| g[1] >= g[0]),
            "layers closer near the floor"
        );
        assert!(gaps[0] < 0.01 && gaps[0] > 0.0099 * 0.99, "{gaps:?}");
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
        let setup = setup(&p);
        let w = build_world(&setup, &[cloud]).unwrap();
        assert_eq!(w.particles.count(Phase::Solid), 1);
        assert!(w.particles.count(Phase::Fluid) < 1000);
        let i = w
            .particles
            .phase
            .iter()
            .position(|&ph| ph == Phase::Solid)
            .unwrap();
        assert!((w.particles.mass[i] - 1600.0 * setup.particle_volume).abs() < 1e-9);
        assert_eq!(w.particles.sediment[i], w.particles.mass[i]);
        assert!(build_world(&setup, &[]).is_err());
    }
}
