//! The neighbor search the solver runs: a built-in by value (so it can skip wall particles'
//! lists), or a plugin's search as a trait object (one call per step, never per pair).

use super::{BruteForce, HashGrid, SortedGrid};
use glam::Vec3A;
use spherode_core::pipeline::StageSpec;
use spherode_core::registry::NeighborSearchKind;
use spherode_core::{NeighborSearch, Neighborhoods, Registry, Result};

/// One of the built-in searches, or any registered one.
pub enum SearchImpl {
    /// `brute_force`.
    BruteForce(BruteForce),
    /// `hash_grid`.
    HashGrid(HashGrid),
    /// `sorted_grid` (boxed: its two cell tables make it the largest by far).
    SortedGrid(Box<SortedGrid>),
    /// Anything else the registry knows (a plugin).
    Other(Box<dyn NeighborSearch>),
}

impl SearchImpl {
    /// The search a pipeline names, created through the registry; a built-in comes back by
    /// value (so the solver can skip wall particles' lists), anything else stays boxed.
    pub fn from_spec(spec: &StageSpec, registry: &Registry) -> Result<SearchImpl> {
        let boxed = registry.create::<NeighborSearchKind>(&spec.kind, &spec.params)?;
        Ok(SearchImpl::from_boxed(boxed))
    }

    /// Takes a built-in search out of its box by value; any other search stays a trait
    /// object.
    pub fn from_boxed(mut boxed: Box<dyn NeighborSearch>) -> SearchImpl {
        if let Some(any) = boxed.as_any_mut() {
            if let Some(s) = any.downcast_mut::<SortedGrid>() {
                return SearchImpl::SortedGrid(Box::new(std::mem::take(s)));
            }
            if let Some(s) = any.downcast_mut::<HashGrid>() {
                return SearchImpl::HashGrid(std::mem::take(s));
            }
            if let Some(s) = any.downcast_mut::<BruteForce>() {
                return SearchImpl::BruteForce(std::mem::take(s));
            }
        }
        SearchImpl::Other(boxed)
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

    /// [`Self::find_where`] for particles of which those where `is_static` holds stay put:
    /// `sorted_grid` keeps them in a table of its own, sorted once (see
    /// [`SortedGrid::find_split`]); the other searches search everything as usual.
    pub fn find_split(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        is_static: &(impl Fn(usize) -> bool + Sync),
        query: &(impl Fn(usize) -> bool + Sync),
        out: &mut Neighborhoods,
    ) {
        match self {
            SearchImpl::SortedGrid(s) => s.find_split(positions, radius, is_static, query, out),
            _ => self.find_where(positions, radius, query, out),
        }
    }

    /// Leaves `sorted_grid`'s lists in its cell tables' order instead of ascending (see
    /// [`SortedGrid::set_cell_order`]); the other searches keep theirs ascending.
    pub fn set_cell_order(&mut self, on: bool) {
        if let SearchImpl::SortedGrid(s) = self {
            s.set_cell_order(on);
        }
    }

    /// Whether the lists come in the search's cell order rather than ascending.
    pub fn cell_order(&self) -> bool {
        matches!(self, SearchImpl::SortedGrid(s) if s.cell_order())
    }

    /// Tells the search the particles were reordered by its last hint.
    pub fn hint_applied(&mut self) {
        if let SearchImpl::SortedGrid(s) = self {
            s.hint_applied();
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
