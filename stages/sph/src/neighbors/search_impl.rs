//! The neighbor search the solver runs: a built-in by value (so it can skip wall particles'
//! lists), or a plugin's search as a trait object (one call per step, never per pair).

use super::{BruteForce, GridParams, HashGrid, SortedGrid};
use glam::Vec3A;
use spherode_core::pipeline::StageSpec;
use spherode_core::registry::{parse_params, NeighborSearchKind};
use spherode_core::{NeighborSearch, Neighborhoods, Registry, Result};

/// One of the built-in searches, or any registered one.
pub enum SearchImpl {
    /// `brute_force`.
    BruteForce(BruteForce),
    /// `hash_grid`.
    HashGrid(HashGrid),
    /// `sorted_grid`.
    SortedGrid(SortedGrid),
    /// Anything else the registry knows (a plugin).
    Other(Box<dyn NeighborSearch>),
}

impl SearchImpl {
    /// The search a pipeline names.
    pub fn from_spec(spec: &StageSpec, registry: &Registry) -> Result<SearchImpl> {
        let grid = |name| parse_params::<GridParams>("neighbor_search", name, &spec.params);
        Ok(match spec.kind.as_str() {
            "brute_force" => {
                registry.check::<NeighborSearchKind>("brute_force")?;
                SearchImpl::BruteForce(BruteForce::default())
            }
            "hash_grid" => SearchImpl::HashGrid(HashGrid::new(grid("hash_grid")?)?),
            "sorted_grid" => SearchImpl::SortedGrid(SortedGrid::new(grid("sorted_grid")?)?),
            other => SearchImpl::Other(registry.create::<NeighborSearchKind>(other, &spec.params)?),
        })
    }

    /// The registered name.
    pub fn name(&self) -> &str {
        match self {
            SearchImpl::BruteForce(s) => s.name(),
            SearchImpl::HashGrid(s) => s.name(),
            SearchImpl::SortedGrid(s) => s.name(),
            SearchImpl::Other(s) => s.name(),
        }
    }

    /// Neighbors of every point where `query` holds (others get empty lists, except with a
    /// plugin search, which fills every list).
    pub fn find_where(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        query: &(impl Fn(usize) -> bool + Sync),
        out: &mut Neighborhoods,
    ) {
        match self {
            SearchImpl::BruteForce(s) => s.find_where(positions, radius, query, out),
            SearchImpl::HashGrid(s) => s.find_where(positions, radius, query, out),
            SearchImpl::SortedGrid(s) => s.find_where(positions, radius, query, out),
            SearchImpl::Other(s) => s.find(positions, radius, out),
        }
    }

    /// The spatial permutation of the last search, if it computed one.
    pub fn reorder_hint(&self) -> Option<&[u32]> {
        match self {
            SearchImpl::BruteForce(_) | SearchImpl::HashGrid(_) => None,
            SearchImpl::SortedGrid(s) => s.reorder_hint(),
            SearchImpl::Other(s) => s.reorder_hint(),
        }
    }
}
