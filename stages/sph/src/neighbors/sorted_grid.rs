//! `sorted_grid`: particles sorted by flattened cell index (x fastest) with a radix sort, a
//! cell-start table, and a 27-cell lookup walked as 9 contiguous runs of 3 cells (with
//! `cell_factor` < 1, finer cells and a (2k+1)³ lookup that tests fewer candidates).
//!
//! After Bayraktar, Güdükbay & Özgüç ("GPU-based neighbor-search algorithm for particle
//! simulations") and Green's CUDA particles. The sort order is also a spatial permutation:
//! the solver reorders particles by it so neighbors sit close in memory.
//!
//! The solver's search ([`SortedGrid::find_split`]) keeps the static particles (walls,
//! uneroded solids) in a table of their own, sorted once: each step sorts only the particles
//! that move (see [`super::static_cells`]).

use super::cell_table::CellTable;
use super::csr::{fill, Blocks, ListOrder, Scan};
use super::static_cells::StaticCells;
use super::GridParams;
use glam::Vec3A;
use spherode_core::{NeighborSearch, Neighborhoods, Result};

/// Cells per point a table may have: enough that `cell_factor` 0.5 keeps its fine cells
/// over a scene whose particles fill a fraction of their bounding box.
const CELLS_PER_POINT: u64 = 8;

/// The fewest cells a moving table may have (a few points need no coarse grid).
const MIN_CELLS: u64 = 4096;

/// The fewest cells the static table may have: it is sorted once, and walls fill only the
/// surface of their box, so it may spend more cells per point (8 MB of cell starts).
const MIN_STATIC_CELLS: u64 = 1 << 21;

/// The sorted-grid search and its reusable buffers.
#[derive(Debug, Default)]
pub struct SortedGrid {
    params: GridParams,
    /// The points sorted this search: all of them, or with a split search the moving ones.
    moving: CellTable,
    /// The static points of a split search, kept between searches.
    fixed: StaticCells,
    /// Points of a split search outside the static table, in index order.
    members: Vec<u32>,
    /// The permutation of a split search: the moving table's order, then the static table's.
    hint: Vec<u32>,
    split: bool,
    blocks: Blocks,
    has_hint: bool,
    /// Lists left in the tables' order (see [`Self::set_cell_order`]).
    cell_order: bool,
}

/// The tables a lookup walks: the moving points, then (in a split search) the static ones.
struct Lookup<'a> {
    pos: &'a [Vec3A],
    moving: &'a CellTable,
    fixed: Option<&'a CellTable>,
    order: ListOrder,
}

impl Scan for Lookup<'_> {
    #[inline]
    fn scan_into(&self, i: usize, list: &mut Vec<u32>) {
        let p = self.pos[i];
        self.moving.scan_into(p, list);
        if let Some(fixed) = self.fixed {
            fixed.scan_into(p, list);
        }
    }

    fn order(&self) -> ListOrder {
        self.order
    }
}

impl SortedGrid {
    /// A search with these parameters.
    pub fn new(params: GridParams) -> Result<SortedGrid> {
        super::check_factor("sorted_grid", &params, 0.25)?;
        Ok(SortedGrid {
            params,
            ..Default::default()
        })
    }

    /// With `on`, every list is left in the order the lookup finds it (the moving table's
    /// hits, then the static table's, each in cell order) instead of sorted ascending: the
    /// same order on every run of a pipeline, since the tables' order follows the particles'
    /// positions and indices, on any number of threads. A list sorted is a set in one
    /// canonical order, which a caller needs only to compare lists from different searches
    /// (or to keep a promise of ascending lists to a plugin); sorting each one cost the splash
    /// scene's DFSPH step 2.4 ms of its 10 ms search (alternated runs over 0.5 s: the
    /// neighbour phase 9.7–11.5 → 7.7–8.5 ms a step).
    pub fn set_cell_order(&mut self, on: bool) {
        self.cell_order = on;
    }

    /// Whether the lists are left in cell order ([`Self::set_cell_order`]).
    pub fn cell_order(&self) -> bool {
        self.cell_order
    }

    /// The order [`fill`] leaves a lookup's lists in.
    fn list_order(&self) -> ListOrder {
        if self.cell_order {
            ListOrder::AsFound
        } else {
            ListOrder::Sort
        }
    }

    /// Like [`NeighborSearch::find`], but leaves the lists of points where `query` is false
    /// empty (the solver skips wall particles this way).
    pub fn find_where(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        query: &(impl Fn(usize) -> bool + Sync),
        out: &mut Neighborhoods,
    ) {
        let n = positions.len();
        if !self.usable(n, radius, out) {
            return;
        }
        self.split = false;
        let factor = self.params.cell_factor;
        self.moving
            .build(positions, None, radius, factor, CELLS_PER_POINT, MIN_CELLS);
        let lookup = Lookup {
            pos: positions,
            moving: &self.moving,
            fixed: None,
            order: self.list_order(),
        };
        fill(n, &lookup, query, &mut self.blocks, out);
        self.has_hint = true;
    }

    /// [`Self::find_where`] for a world whose points where `is_static` holds do not move:
    /// they are sorted into a table of their own once and looked up from it while they stay
    /// where they were, so a search sorts only the moving points. A static point that moved
    /// or stopped being static is dropped from that table (and sorted with the moving ones);
    /// the table is rebuilt only when many have. The lists are the same as
    /// [`Self::find_where`]'s.
    pub fn find_split(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        is_static: &(impl Fn(usize) -> bool + Sync),
        query: &(impl Fn(usize) -> bool + Sync),
        out: &mut Neighborhoods,
    ) {
        let n = positions.len();
        if !self.usable(n, radius, out) {
            return;
        }
        self.split = true;
        let factor = self.params.cell_factor;
        self.fixed.update(
            positions,
            radius,
            factor,
            (CELLS_PER_POINT, MIN_STATIC_CELLS),
            is_static,
            &mut self.members,
        );
        self.moving.build(
            positions,
            Some(&self.members),
            radius,
            factor,
            CELLS_PER_POINT,
            MIN_CELLS,
        );
        let lookup = Lookup {
            pos: positions,
            moving: &self.moving,
            fixed: Some(self.fixed.table()),
            order: self.list_order(),
        };
        fill(n, &lookup, query, &mut self.blocks, out);
        self.hint.clear();
        self.hint.extend_from_slice(&self.moving.order);
        self.fixed.live_order(&mut self.hint);
        self.has_hint = true;
    }

    /// Tells the search that the caller has reordered its particles by
    /// [`NeighborSearch::reorder_hint`]: the static table follows its particles to their new
    /// places instead of being rebuilt.
    pub fn hint_applied(&mut self) {
        if self.split && self.has_hint {
            self.fixed.renumber_after_hint(self.moving.len());
        }
        // The hint described the old order; it must not be applied twice.
        self.has_hint = false;
    }

    /// Times a split search has sorted its static table: once for a run whose walls stand
    /// still (reorders included), more as erosion changes a solid.
    pub fn static_sorts(&self) -> u64 {
        self.fixed.sorts
    }

    /// False (with `out` emptied) when there is nothing to search.
    fn usable(&mut self, n: usize, radius: f32, out: &mut Neighborhoods) -> bool {
        assert!(n < u32::MAX as usize / 2, "too many points for u32 indices");
        if n == 0 || radius.is_nan() || radius <= 0.0 {
            out.reset(n);
            self.has_hint = false;
            return false;
        }
        true
    }
}

impl NeighborSearch for SortedGrid {
    fn name(&self) -> &str {
        "sorted_grid"
    }

    fn find(&mut self, positions: &[Vec3A], radius: f32, out: &mut Neighborhoods) {
        self.find_where(positions, radius, &|_| true, out);
    }

    fn reorder_hint(&self) -> Option<&[u32]> {
        match (self.has_hint, self.split) {
            (false, _) => None,
            (true, false) => Some(&self.moving.order[..]),
            (true, true) => Some(&self.hint[..]),
        }
    }

    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(self)
    }
}
