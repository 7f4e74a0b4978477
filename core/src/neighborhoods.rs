//! Neighbor lists in compressed sparse row form.
//!
//! One flat index array plus offsets: no allocation per particle, cache-friendly iteration,
//! and the same layout a GPU buffer or a plugin's caller-owned slice can hold.

/// For each particle `i`, the indices `j` with |x_i − x_j| < radius, **including `i` itself**,
/// stored in `indices[offsets[i]..offsets[i+1]]`, sorted ascending: the order every search's
/// `find` gives and a plugin is handed. (The SPH solver keeps its own lists in its search's
/// cell order under a built-in implicit pressure solver, which reads them only as sets.)
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Neighborhoods {
    /// `len + 1` offsets into `indices`.
    pub offsets: Vec<u32>,
    /// Neighbor indices of all particles, back to back.
    pub indices: Vec<u32>,
}

impl Neighborhoods {
    /// Number of particles described.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when no particle is described.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbors of particle `i` (itself included).
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Total number of (i, j) pairs stored.
    pub fn pair_count(&self) -> usize {
        self.indices.len()
    }

    /// Clears to `n` empty lists, keeping the allocations.
    pub fn reset(&mut self, n: usize) {
        self.offsets.clear();
        self.offsets.resize(n + 1, 0);
        self.indices.clear();
    }
}
