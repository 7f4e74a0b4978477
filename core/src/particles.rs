//! The particle state, as a structure of arrays.
//!
//! Hot loops touch one or two fields at a time (positions in the neighbor search, densities
//! in the pressure pass), so each field is its own contiguous array rather than one struct per
//! particle.

use glam::Vec3A;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// What a particle is; decides which forces act on it and how it is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[repr(u8)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Moving fluid.
    #[default]
    Fluid = 0,
    /// Erodible solid made from a sampled mesh; static until it erodes.
    Solid = 1,
    /// Eroded solid carried by the fluid: a parcel of grains that drag, buoyancy and gravity
    /// move through the water (it takes no part in the fluid's density or pressure).
    Sediment = 2,
    /// A static wall particle of the domain box; never erodes.
    Boundary = 3,
}

impl Phase {
    /// The code written to PLY and CSV files.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The phase for a code read back from a file.
    pub fn from_code(code: u8) -> Option<Phase> {
        match code {
            0 => Some(Phase::Fluid),
            1 => Some(Phase::Solid),
            2 => Some(Phase::Sediment),
            3 => Some(Phase::Boundary),
            _ => None,
        }
    }

    /// True for particles that the integrator moves.
    pub fn is_dynamic(self) -> bool {
        matches!(self, Phase::Fluid | Phase::Sediment)
    }

    /// True for particles that stand still and hold the fluid back (erodible solid and
    /// walls): the boundary of the SPH sums. Sediment grains are neither fluid nor static:
    /// they move through the water by drag and buoyancy, outside its pressure sums.
    pub fn is_static(self) -> bool {
        matches!(self, Phase::Solid | Phase::Boundary)
    }
}

/// All particles of a world, one array per attribute, all of the same length.
///
/// Serde goes through the derived code (`remote = "Self"` makes it inherent functions) and the
/// trait impls below add one step: data written before particles had ids gets ids 0..n.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(remote = "Self")]
pub struct Particles {
    /// Positions in metres.
    pub position: Vec<Vec3A>,
    /// Velocities in m/s.
    pub velocity: Vec<Vec3A>,
    /// Accelerations from the last force evaluation, m/s².
    pub acceleration: Vec<Vec3A>,
    /// Densities from the last summation, kg/m³.
    pub density: Vec<f32>,
    /// Pressures from the equation of state, Pa.
    pub pressure: Vec<f32>,
    /// Masses in kg (ρ0·spacing³ for fluid).
    pub mass: Vec<f32>,
    /// The phase of each particle.
    pub phase: Vec<Phase>,
    /// Colour-field surface normal (not unit; its length says how much of a surface it is).
    pub normal: Vec<Vec3A>,
    /// Boundary volume weight ψ (Akinci et al. 2012) for static particles, 0 for fluid.
    pub psi: Vec<f32>,
    /// Force the fluid exerts on each static particle in the last step (N); what erodes it.
    pub traction: Vec<Vec3A>,
    /// Per phase: erodible mass left on a solid particle (kg); sediment mass carried by a fluid
    /// particle (kg); on a sediment grain, how long it has rested on the bed (s).
    pub sediment: Vec<f32>,
    /// A stable id per particle, its index in push order; the solver reorders particles along
    /// the spatial sort, so the index changes while the id does not, and tools that follow a
    /// particle from frame to frame (ParaView, Blender) key on it.
    #[serde(default)]
    pub id: Vec<u32>,
    /// On solid particles, how deep below their solid's surface they were made (m): once
    /// erosion exposes one, how deep the bed has worn there (renderers colour by it). 0 on
    /// other phases, and on grains deposited back onto the bed (they are new surface).
    #[serde(default)]
    pub depth: Vec<f32>,
    /// While erosion has just changed the walls: the Akinci weight each particle's ψ is
    /// relaxing toward (the solver eases ψ to it over 10 ms, so the water beside a changed
    /// wall is not blasted away); empty when no relaxation is under way. Part of the state, so
    /// a resumed run relaxes exactly as the uninterrupted one.
    #[serde(default)]
    pub psi_target: Vec<f32>,
}

impl Serialize for Particles {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Particles::serialize(self, s)
    }
}

impl<'de> Deserialize<'de> for Particles {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut p = Particles::deserialize(d)?;
        if p.depth.is_empty() {
            p.depth = vec![0.0; p.len()];
        }
        if p.id.is_empty() {
            p.id = (0..p.len() as u32).collect();
        } else if p.id.len() != p.len() {
            return Err(serde::de::Error::custom(format!(
                "particles: {} ids for {} positions",
                p.id.len(),
                p.len()
            )));
        }
        Ok(p)
    }
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends one particle at rest with the given mass and phase; its id is its index now.
    pub fn push(&mut self, position: Vec3A, velocity: Vec3A, mass: f32, phase: Phase) {
        self.position.push(position);
        self.velocity.push(velocity);
        self.acceleration.push(Vec3A::ZERO);
        self.density.push(0.0);
        self.pressure.push(0.0);
        self.mass.push(mass);
        self.phase.push(phase);
        self.normal.push(Vec3A::ZERO);
        self.psi.push(0.0);
        self.traction.push(Vec3A::ZERO);
        self.sediment.push(0.0);
        self.id.push(self.id.len() as u32);
        self.depth.push(0.0);
        if !self.psi_target.is_empty() {
            self.psi_target.push(0.0);
        }
    }

    /// Reorders every array so that new index `i` holds old particle `order[i]`; used to keep
    /// spatial neighbors close in memory. `scratch` avoids allocating on every call.
    /// A tail that the order maps to itself (the walls, once sorted last) is not touched.
    pub fn permute(&mut self, order: &[u32], scratch: &mut PermuteScratch) {
        assert_eq!(order.len(), self.len(), "permutation length");
        let order = moved_prefix(order);
        permute_vec(&mut self.position, order, &mut scratch.v3);
        permute_vec(&mut self.velocity, order, &mut scratch.v3);
        permute_vec(&mut self.acceleration, order, &mut scratch.v3);
        permute_vec(&mut self.normal, order, &mut scratch.v3);
        permute_vec(&mut self.traction, order, &mut scratch.v3);
        permute_vec(&mut self.density, order, &mut scratch.f);
        permute_vec(&mut self.pressure, order, &mut scratch.f);
        permute_vec(&mut self.mass, order, &mut scratch.f);
        permute_vec(&mut self.psi, order, &mut scratch.f);
        permute_vec(&mut self.sediment, order, &mut scratch.f);
        permute_vec(&mut self.depth, order, &mut scratch.f);
        if !self.psi_target.is_empty() {
            permute_vec(&mut self.psi_target, order, &mut scratch.f);
        }
        permute_vec(&mut self.phase, order, &mut scratch.phase);
        permute_vec(&mut self.id, order, &mut scratch.id);
    }

    /// Count of particles in `phase`.
    pub fn count(&self, phase: Phase) -> usize {
        self.phase.iter().filter(|&&p| p == phase).count()
    }

    /// Total mass including sediment carried by fluid particles (kg); conserved by erosion.
    pub fn total_mass(&self) -> f64 {
        let mut m = 0.0f64;
        for i in 0..self.len() {
            if self.phase[i] == Phase::Boundary {
                continue;
            }
            m += self.mass[i] as f64;
            if self.phase[i] == Phase::Fluid {
                m += self.sediment[i] as f64;
            }
        }
        m
    }

    /// Kinetic energy of the moving particles (J).
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .filter(|&i| self.phase[i].is_dynamic())
            .map(|i| 0.5 * self.mass[i] as f64 * self.velocity[i].length_squared() as f64)
            .sum()
    }

    /// How deep the bed has worn at solid particle `i` (m), for colouring and export: its
    /// depth below the solid's surface as sampled plus the share of its own cell worn away
    /// (1 − erodible mass left / mass, times `spacing`) once it has started to wear, and 0
    /// while its erodible mass is whole (untouched surface, and interior particles that show
    /// between the surface's splats). A material with `erodible_fraction` < 1 starts below
    /// whole, so every particle of it counts as worn. 0 for other phases.
    pub fn eroded_depth(&self, i: usize, spacing: f32) -> f32 {
        if self.phase[i] != Phase::Solid || self.mass[i].is_nan() || self.mass[i] <= 0.0 {
            return 0.0;
        }
        let left = self.sediment[i] / self.mass[i];
        if left >= 1.0 {
            return 0.0;
        }
        self.depth.get(i).copied().unwrap_or(0.0) + (1.0 - left.max(0.0)) * spacing
    }

    /// Largest speed among moving particles (m/s).
    pub fn max_speed(&self) -> f32 {
        (0..self.len())
            .filter(|&i| self.phase[i].is_dynamic())
            .map(|i| self.velocity[i].length())
            .fold(0.0, f32::max)
    }
}

/// Reusable buffers for [`Particles::permute`].
#[derive(Debug, Default)]
pub struct PermuteScratch {
    v3: Vec<Vec3A>,
    f: Vec<f32>,
    phase: Vec<Phase>,
    id: Vec<u32>,
}

/// `order` without the tail it maps to itself: a permutation of the prefix it leaves.
fn moved_prefix(order: &[u32]) -> &[u32] {
    let n = order.len();
    let fixed = order
        .iter()
        .rev()
        .enumerate()
        .take_while(|&(k, &o)| o as usize == n - 1 - k)
        .count();
    &order[..n - fixed]
}

/// Reorders `data[..order.len()]` so that slot `i` holds old `data[order[i]]`.
fn permute_vec<T: Copy>(data: &mut [T], order: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(order.iter().map(|&o| data[o as usize]));
    data[..order.len()].copy_from_slice(scratch);
}

/// Reorders a per-particle array the way [`Particles::permute`] reorders the particles, so a
/// solver's own per-particle state (a warm start) follows them.
pub fn permute_values(data: &mut [f32], order: &[u32], scratch: &mut PermuteScratch) {
    assert_eq!(order.len(), data.len(), "permutation length");
    permute_vec(data, moved_prefix(order), &mut scratch.f);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_moves_every_field_together() {
        let mut p = Particles::default();
        for i in 0..4 {
            p.push(Vec3A::splat(i as f32), Vec3A::ZERO, i as f32, Phase::Fluid);
        }
        p.phase[3] = Phase::Solid;
        let mut s = PermuteScratch::default();
        p.permute(&[3, 2, 1, 0], &mut s);
        assert_eq!(p.mass, vec![3.0, 2.0, 1.0, 0.0]);
        assert_eq!(p.position[0], Vec3A::splat(3.0));
        assert_eq!(p.phase[0], Phase::Solid);
    }

    fn four() -> Particles {
        let mut p = Particles::default();
        for i in 0..4 {
            p.push(Vec3A::splat(i as f32), Vec3A::ZERO, 1.0, Phase::Fluid);
        }
        p
    }

    #[test]
    fn ids_follow_their_particles_through_permutes() {
        let mut p = four();
        assert_eq!(p.id, vec![0, 1, 2, 3]);
        let mut s = PermuteScratch::default();
        p.permute(&[2, 0, 3, 1], &mut s);
        p.permute(&[1, 2, 3, 0], &mut s);
        // Old particle k sat at position k: its id still names that position.
        for i in 0..p.len() {
            assert_eq!(p.position[i], Vec3A::splat(p.id[i] as f32), "{:?}", p.id);
        }
        assert_ne!(p.id, vec![0, 1, 2, 3], "the permutes moved something");
        p.push(Vec3A::ZERO, Vec3A::ZERO, 1.0, Phase::Solid);
        assert_eq!(p.id[4], 4, "a new particle takes the next id");
    }

    #[test]
    fn data_without_ids_gets_ids_in_order_and_ids_round_trip() {
        let mut p = four();
        p.permute(&[3, 2, 1, 0], &mut PermuteScratch::default());
        let text = ron::to_string(&p).unwrap();
        let back: Particles = ron::from_str(&text).unwrap();
        assert_eq!(back, p, "ids survive a round trip");

        let without = text.replace(",id:[3,2,1,0]", "");
        assert_ne!(without, text, "{text}");
        let old: Particles = ron::from_str(&without).unwrap();
        assert_eq!(old.id, vec![0, 1, 2, 3]);
        assert_eq!(old.position, p.position);

        let short = text.replace("id:[3,2,1,0]", "id:[3]");
        assert_ne!(short, text, "{text}");
        let e = ron::from_str::<Particles>(&short).unwrap_err().to_string();
        assert!(e.contains("1 ids for 4"), "{e}");
    }
}
