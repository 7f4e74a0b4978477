//! Verlet lists with a skin (Verlet 1967; Domínguez, Crespo, Gómez-Gesteira & Marongiu 2011
//! for SPH): the search runs at a radius (1 + skin)·h, and while no particle has moved more
//! than half the skin from where that search saw it, each step's lists are those candidates
//! filtered to h. Two particles within h now were within h plus their two displacements then,
//! so no pair is missed, and the test and the order are the search's own: the lists are bit
//! for bit those a search would give.
//!
//! A weakly compressible step moves the fastest particle a few hundredths of h, so the
//! search runs every few steps and each step between only walks its candidates (a third more
//! than its neighbours at a skin of 0.1 h) instead of sorting and scanning the grid. An
//! implicit solver's step is ten times longer and moves particles past half the skin at
//! every step; there the skin pauses ([`IDLE_LIMIT`], [`PAUSE`]) and the search runs at h.
//!
//! Everything is checked against the particles as they are, slot by slot: a displacement
//! past the bound (a reorder, which moves particles between slots, counts as one; so does a
//! caller writing positions), a particle that became or stopped being a wall particle (which
//! has no list), a different particle count or radius each start a search.

use super::csr::{fill, Blocks, ListOrder, Scan};
use super::{within, SearchImpl};
use crate::kernels::as_lanes;
use glam::{Mat4, Vec3A, Vec4};
use rayon::prelude::*;
use spherode_core::{Neighborhoods, Particles, Phase};

/// Of the bound half the skin sets on a displacement, what is used: the margin keeps f32
/// rounding in the distances from ever mattering.
const SAFETY: f32 = 0.99;

/// Candidate searches in a row that served no other call before the skin pauses: the
/// particles move half the skin a call (an implicit solver's steps), and a search at the
/// wider radius then costs a third more for nothing (10 % slower on the splash scene).
const IDLE_LIMIT: u32 = 3;

/// Calls the skin pauses for, searching at the radius, before it tries again.
const PAUSE: u32 = 100;

/// The candidate lists and what they were found for.
#[derive(Debug, Default)]
pub struct SkinLists {
    /// The skin as a fraction of h (0: every call searches, at h).
    skin: f32,
    /// Lists at (1 + skin)·radius for the particles at `anchor`.
    candidates: Neighborhoods,
    anchor: Vec<Vec3A>,
    /// Which particles had lists (all but wall particles) when the candidates were found.
    listed: Vec<bool>,
    /// The radius the candidates serve (0: none yet, or dropped).
    radius: f32,
    /// Search on every call for now (see [`Self::search_every_call`]).
    always: bool,
    /// Calls the candidates served besides the one that found them.
    served: u32,
    /// Candidate searches in a row that served nothing else.
    idle: u32,
    /// Calls left before the skin is tried again (see [`PAUSE`]).
    paused: u32,
    blocks: Blocks,
    /// Calls that ran the search.
    pub searches: u64,
    /// Calls that only filtered the candidates.
    pub reuses: u64,
}

/// A filter over the candidate lists, in the shape the CSR fill scans with.
struct Filter<'a> {
    candidates: &'a Neighborhoods,
    pos: &'a [Vec3A],
    r2: f32,
    /// The candidates' order, which filtering keeps: a built-in search's lists are
    /// ascending (one in cell order never gets here), and a plugin's are sorted after
    /// filtering, whatever it promised.
    order: ListOrder,
}

impl Scan for Filter<'_> {
    #[inline]
    fn scan_into(&self, i: usize, list: &mut Vec<u32>) {
        let cands = self.candidates.of(i);
        let xi = self.pos[i];
        list.reserve(cands.len());
        let mut len = list.len();
        let out = list.as_mut_ptr();
        // Four candidates at a time: their positions transposed into lanes and the test
        // `within`'s own, (dx² + dy²) + dz² < r², so the lists stay the search's bit for bit.
        let whole = cands.len() / 4 * 4;
        let (px, py, pz) = (Vec4::splat(xi.x), Vec4::splat(xi.y), Vec4::splat(xi.z));
        let r2 = Vec4::splat(self.r2);
        for g in cands[..whole].chunks_exact(4) {
            let at = |n: usize| as_lanes(self.pos[g[n] as usize]);
            let m = Mat4::from_cols(at(0), at(1), at(2), at(3)).transpose();
            let (dx, dy, dz) = (px - m.x_axis, py - m.y_axis, pz - m.z_axis);
            let hits = ((dx * dx + dy * dy) + dz * dz).cmplt(r2).bitmask();
            for (n, &j) in g.iter().enumerate() {
                // SAFETY: as below, one slot per candidate at most.
                unsafe { out.add(len).write(j) };
                len += ((hits >> n) & 1) as usize;
            }
        }
        for &j in &cands[whole..] {
            // SAFETY: `reserve` made room for every candidate; at most one slot per
            // candidate is written past the length.
            unsafe { out.add(len).write(j) };
            len += usize::from(within(xi, self.pos[j as usize], self.r2));
        }
        // SAFETY: slots below `len` were all written above (or were there before).
        unsafe { list.set_len(len) };
    }

    fn order(&self) -> ListOrder {
        self.order
    }
}

impl SkinLists {
    /// Lists with a skin of `skin` times the radius (0: none). Until the solver says
    /// otherwise, every call searches at the radius: the evaluations before a run's first
    /// step are the search that step's reorder follows.
    pub fn new(skin: f32) -> SkinLists {
        SkinLists {
            // A NaN or negative skin is none.
            skin: skin.max(0.0),
            always: true,
            ..Default::default()
        }
    }

    /// The solver's lists within `radius` for `p` as it is: every dynamic particle's
    /// neighbours, solids' too (erosion reads them), none for wall particles (their
    /// traction is scattered from the fluid side); the static particles are `search`'s
    /// static table ([`SearchImpl::find_split`]).
    pub fn find(
        &mut self,
        search: &mut SearchImpl,
        p: &Particles,
        radius: f32,
        out: &mut Neighborhoods,
    ) {
        let phase = &p.phase;
        let is_static = |i: usize| !phase[i].is_dynamic();
        let query = |i: usize| phase[i] != Phase::Boundary;
        if self.paused > 0 && !self.always {
            self.paused -= 1;
        }
        // A search that leaves its lists in cell order takes no skin: the skin's lists,
        // found in a wider search's cells, would hold the same pairs in another order, and
        // the run with a skin would round its sums differently from the run without one.
        let mut plain = self.skin == 0.0 || self.always || self.paused > 0 || search.cell_order();
        let serves = !plain && self.still_serve(p, radius);
        if !plain && !serves && self.radius > 0.0 {
            // The candidates are spent: did they serve any call but their first?
            self.idle = if self.served == 0 { self.idle + 1 } else { 0 };
            if self.idle >= IDLE_LIMIT {
                self.idle = 0;
                self.paused = PAUSE;
                plain = true;
            }
        }
        if plain {
            search.find_split(&p.position, radius, &is_static, &query, out);
            self.searches += 1;
            // The candidates' search is no longer the last one: its sort (and so the
            // search's reorder hint) is this one's.
            self.radius = 0.0;
            return;
        }
        if serves {
            self.served += 1;
            self.reuses += 1;
        } else {
            let reach = radius * (1.0 + self.skin);
            search.find_split(&p.position, reach, &is_static, &query, &mut self.candidates);
            self.anchor.clone_from(&p.position);
            self.listed.clear();
            self.listed
                .extend(p.phase.iter().map(|&ph| ph != Phase::Boundary));
            self.radius = radius;
            self.served = 0;
            self.searches += 1;
        }
        let filter = Filter {
            candidates: &self.candidates,
            pos: &p.position,
            r2: radius * radius,
            order: match search {
                SearchImpl::Other(_) => ListOrder::Sort,
                _ => ListOrder::Ascending,
            },
        };
        // Every list filtered, as the search left it (a plugin's search fills walls' lists
        // too), so the lists are the search's own in every case.
        fill(p.len(), &filter, &|_| true, &mut self.blocks, out);
    }

    /// Whether the skin is pausing (it served nothing lately).
    pub fn paused(&self) -> bool {
        self.paused > 0
    }

    /// While `on`, every call searches at the radius itself, as with no skin. The solver
    /// turns it on for a reorder step and the step before it: the reorder follows the last
    /// search's sort, whose cells are the radius's, and with the same search behind it the
    /// particles land in the same order as without a skin, so a run with a skin is the run
    /// without one, bit for bit (sums in another order would round differently).
    pub fn search_every_call(&mut self, on: bool) {
        self.always = on;
    }

    /// Whether the candidates still hold every pair within `radius` of `p`: same radius
    /// and particles, the same particles with lists, and no particle farther than half the
    /// skin from its anchor (a NaN position fails, so a blown-up particle gets a search of
    /// its own). Erosion's changes of phase (solid to sediment and back) keep the
    /// candidates: which of its neighbours are static only changes how a search finds them.
    fn still_serve(&self, p: &Particles, radius: f32) -> bool {
        if self.radius != radius
            || self.anchor.len() != p.len()
            || self.candidates.len() != p.len()
            || self
                .listed
                .iter()
                .zip(&p.phase)
                .any(|(&listed, &ph)| listed != (ph != Phase::Boundary))
        {
            return false;
        }
        let bound = 0.5 * self.skin * radius * SAFETY;
        let bound2 = bound * bound;
        p.position
            .par_iter()
            .with_min_len(4096)
            .zip(self.anchor.par_iter())
            .all(|(x, a)| (*x - *a).length_squared() < bound2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::GridParams;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn search() -> SearchImpl {
        SearchImpl::SortedGrid(Box::new(
            crate::neighbors::SortedGrid::new(GridParams::default()).unwrap(),
        ))
    }

    /// A block of fluid over a floor of walls, jittered.
    fn particles(rng: &mut impl Rng) -> Particles {
        let mut p = Particles::default();
        for i in 0..12 {
            for j in 0..12 {
                for k in 0..12 {
                    let x = Vec3A::new(i as f32, j as f32, k as f32) * 0.01;
                    let jitter = Vec3A::new(rng.random(), rng.random(), rng.random()) * 0.004;
                    let phase = if j < 2 { Phase::Boundary } else { Phase::Fluid };
                    p.push(x + jitter, Vec3A::ZERO, 1.0, phase);
                }
            }
        }
        p
    }

    #[test]
    fn the_filtered_lists_are_the_searchs_lists_as_the_particles_move() {
        let mut rng = Pcg64::seed_from_u64(3);
        let mut p = particles(&mut rng);
        let radius = 0.02;
        let (mut skin, mut plain) = (SkinLists::new(0.2), SkinLists::new(0.0));
        skin.search_every_call(false);
        let (mut s1, mut s2) = (search(), search());
        for step in 0..40 {
            let (mut a, mut b) = (Neighborhoods::default(), Neighborhoods::default());
            skin.find(&mut s1, &p, radius, &mut a);
            plain.find(&mut s2, &p, radius, &mut b);
            assert_eq!(a.offsets, b.offsets, "step {step}");
            assert_eq!(a.indices, b.indices, "step {step}");
            // Moving particles drift up to 0.4 mm a step (a fifth of the skin's bound).
            for (x, ph) in p.position.iter_mut().zip(&p.phase) {
                if ph.is_dynamic() {
                    *x += Vec3A::new(rng.random(), rng.random(), rng.random()) * 0.0004 - 0.0002;
                }
            }
            // A wall particle becomes a solid one (it gets a list: a search), and a fluid
            // particle turns solid as a deposit would (the candidates still serve).
            if step == 17 {
                assert_eq!(p.phase[300], Phase::Boundary);
                p.phase[300] = Phase::Solid;
            }
            if step == 23 {
                p.phase[1000] = Phase::Solid;
            }
        }
        assert!(skin.reuses > 20, "{} reuses", skin.reuses);
        assert!(skin.searches >= 2, "{} searches", skin.searches);
    }

    #[test]
    fn a_jump_past_the_skin_searches_again() {
        let mut rng = Pcg64::seed_from_u64(4);
        let mut p = particles(&mut rng);
        let mut skin = SkinLists::new(0.1);
        skin.search_every_call(false);
        let mut s = search();
        let mut out = Neighborhoods::default();
        skin.find(&mut s, &p, 0.02, &mut out);
        skin.find(&mut s, &p, 0.02, &mut out);
        assert_eq!((skin.searches, skin.reuses), (1, 1));
        // 0.9 mm, just under half the skin of 2 mm: still served.
        p.position[500].x += 0.0009;
        skin.find(&mut s, &p, 0.02, &mut out);
        assert_eq!(skin.searches, 1);
        p.position[500].x += 0.0003;
        skin.find(&mut s, &p, 0.02, &mut out);
        assert_eq!(skin.searches, 2);
        p.position[7] = Vec3A::NAN;
        skin.find(&mut s, &p, 0.02, &mut out);
        assert_eq!(skin.searches, 3);
    }

    #[test]
    fn a_skin_that_serves_nothing_pauses_and_comes_back() {
        let mut rng = Pcg64::seed_from_u64(5);
        let mut p = particles(&mut rng);
        let (mut skin, mut plain) = (SkinLists::new(0.1), SkinLists::new(0.0));
        skin.search_every_call(false);
        let (mut s1, mut s2) = (search(), search());
        let mut states = Vec::new();
        for call in 0..(PAUSE as usize + 20) {
            let (mut a, mut b) = (Neighborhoods::default(), Neighborhoods::default());
            skin.find(&mut s1, &p, 0.02, &mut a);
            plain.find(&mut s2, &p, 0.02, &mut b);
            assert_eq!(
                (a.offsets, a.indices),
                (b.offsets, b.indices),
                "call {call}"
            );
            states.push(skin.paused());
            // Every fluid particle moves 1.5 mm a call, past half the skin (1 mm).
            for (x, ph) in p.position.iter_mut().zip(&p.phase) {
                if ph.is_dynamic() {
                    x.y += 0.0015;
                }
            }
        }
        // Found at call 0, spent at 1, 2 and 3 with nothing served: paused from call 3 for
        // PAUSE calls, then tried again (and paused again three calls later).
        let (limit, pause) = (IDLE_LIMIT as usize, PAUSE as usize);
        assert!(states[..limit].iter().all(|&p| !p), "{states:?}");
        assert!(
            states[limit..limit + pause].iter().all(|&p| p),
            "{states:?}"
        );
        assert!(!states[limit + pause], "tried again: {states:?}");
        assert!(states[limit + pause + limit], "paused again: {states:?}");
        assert_eq!(skin.reuses, 0);
    }
}
