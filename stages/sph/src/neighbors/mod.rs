//! Fixed-radius neighbor searches producing CSR [`Neighborhoods`].
//!
//! All three searches answer exactly the same question with the same arithmetic
//! ([`within`]), so their outputs are identical: `brute_force` is the O(N²) oracle,
//! `hash_grid` hashes cells into a compact table (Teschner et al. 2003, Ihmsen et al. 2011),
//! `sorted_grid` sorts particles by flattened cell index with a radix sort and walks a
//! cell-start table (Bayraktar et al.; Green's CUDA particles), and also yields the spatial
//! permutation the solver reorders particles by.

mod brute_force;
mod cell_table;
mod csr;
mod hash_grid;
mod radix;
mod search_impl;
mod skin_lists;
mod sorted_grid;
mod static_cells;

pub use brute_force::BruteForce;
pub use hash_grid::HashGrid;
pub use search_impl::SearchImpl;
pub use skin_lists::SkinLists;
pub use sorted_grid::SortedGrid;

use glam::Vec3A;
use spherode_core::registry::{parse_params, NeighborSearchKind};
use spherode_core::Registry;

/// The one neighbor test every search uses, so they agree bit for bit.
#[inline(always)]
pub fn within(a: Vec3A, b: Vec3A, r2: f32) -> bool {
    (a - b).length_squared() < r2
}

/// Grid cells are this much larger than the radius, so that rounding in the cell coordinate
/// can never put two points closer than the radius more than one cell apart.
pub(crate) const CELL_MARGIN: f64 = 1.0 + 1e-4;

/// Parameters shared by the grid searches.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GridParams {
    /// Cell edge as a multiple of the radius: 1 is the textbook 27-cell choice; `sorted_grid`
    /// also takes 0.25..1 (finer cells, a wider lookup, fewer distance tests).
    pub cell_factor: f32,
}

impl Default for GridParams {
    fn default() -> Self {
        GridParams { cell_factor: 1.0 }
    }
}

/// Parameters of `brute_force` (none).
#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoParams {}

/// Registers `brute_force`, `hash_grid` and `sorted_grid` (kind `neighbor_search`).
pub fn register(reg: &mut Registry) {
    reg.builtin::<NeighborSearchKind>(
        "brute_force",
        "all pairs, O(N²): the oracle for tests",
        |params| {
            parse_params::<NoParams>("neighbor_search", "brute_force", params)?;
            Ok(Box::new(BruteForce::default()))
        },
    );
    reg.builtin::<NeighborSearchKind>(
        "hash_grid",
        "spatial hashing of cells into a compact table (Ihmsen et al. 2011)",
        |params| {
            let p = parse_params::<GridParams>("neighbor_search", "hash_grid", params)?;
            Ok(Box::new(HashGrid::new(p)?))
        },
    );
    reg.builtin::<NeighborSearchKind>(
        "sorted_grid",
        "radix sort by flattened cell index, cell-start table, 27 cells; gives a reorder",
        |params| {
            let p = parse_params::<GridParams>("neighbor_search", "sorted_grid", params)?;
            Ok(Box::new(SortedGrid::new(p)?))
        },
    );
}

pub(crate) fn check_params(name: &str, p: &GridParams) -> spherode_core::Result<()> {
    check_factor(name, p, 1.0)
}

/// Refuses a cell factor below `min` (or not finite), naming the stage.
pub(crate) fn check_factor(name: &str, p: &GridParams, min: f32) -> spherode_core::Result<()> {
    if !(p.cell_factor >= min && p.cell_factor.is_finite()) {
        return Err(spherode_core::Error::StageParams {
            kind: "neighbor_search".into(),
            name: name.into(),
            message: format!("cell_factor must be at least {min}, got {}", p.cell_factor),
        });
    }
    Ok(())
}
