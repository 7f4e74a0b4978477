//! The static particles' cell table (walls, uneroded solids): sorted once, then checked each
//! search against the particles as they are, so a search never trusts a stale table.
//!
//! A slot stays live while its particle is still static and exactly where it was sorted; a
//! slot whose particle moved or stopped being static (eroded) is killed in place, and that
//! particle is sorted with the moving ones. New static particles (deposited grains) go with
//! the moving ones too. The table is rebuilt only when such changes pass an eighth of it, so
//! an eroding solid costs a search what changed, not a re-sort of every wall.

use super::cell_table::CellTable;
use glam::Vec3A;

/// Rebuild once dead slots plus static particles outside the table pass 1/`REBUILD_FRACTION`
/// of the table.
const REBUILD_FRACTION: usize = 8;

/// The static table and what checking it against the particles needs.
#[derive(Debug, Default)]
pub(crate) struct StaticCells {
    table: CellTable,
    built: bool,
    factor: f32,
    /// Whether each particle is in a live slot (this search's check).
    in_table: Vec<bool>,
    /// The static particles, gathered for a rebuild.
    statics: Vec<u32>,
    /// Times the table was sorted.
    pub sorts: u64,
}

impl StaticCells {
    /// The table to look static neighbours up in.
    pub fn table(&self) -> &CellTable {
        &self.table
    }

    /// Checks the table against `positions` and `is_static` (rebuilding it when needed, with
    /// at most `max(cells.0 × statics, cells.1)` cells) and writes into `moving` every
    /// particle not in a live slot, in index order.
    pub fn update(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        factor: f32,
        cells: (u64, u64),
        is_static: &(impl Fn(usize) -> bool + Sync),
        moving: &mut Vec<u32>,
    ) {
        if !(self.built && self.table.radius == radius && self.factor == factor) {
            self.rebuild(positions, radius, factor, cells, is_static, moving);
            return;
        }
        let dead = self.check(positions, is_static);
        moving.clear();
        let mut outside = 0usize;
        for (i, &inside) in self.in_table.iter().enumerate() {
            if !inside {
                moving.push(i as u32);
                outside += usize::from(is_static(i) && positions[i].is_finite());
            }
        }
        if (dead + outside) * REBUILD_FRACTION > self.table.len() {
            self.rebuild(positions, radius, factor, cells, is_static, moving);
        }
    }

    /// Kills the slots whose particle moved or is no longer static, marks the live ones in
    /// `in_table`, and returns the dead slots.
    fn check(&mut self, positions: &[Vec3A], is_static: &impl Fn(usize) -> bool) -> usize {
        let n = positions.len();
        self.in_table.clear();
        self.in_table.resize(n, false);
        let mut dead = 0;
        let t = &mut self.table;
        for k in 0..t.len() {
            if t.is_dead(k) {
                dead += 1;
                continue;
            }
            let i = t.order[k] as usize;
            if i < n && !self.in_table[i] && positions[i] == t.slot_pos(k) && is_static(i) {
                self.in_table[i] = true;
            } else {
                t.kill(k);
                dead += 1;
            }
        }
        dead
    }

    /// Sorts every finite static particle into the table; `moving` becomes the rest.
    fn rebuild(
        &mut self,
        positions: &[Vec3A],
        radius: f32,
        factor: f32,
        cells: (u64, u64),
        is_static: &(impl Fn(usize) -> bool + Sync),
        moving: &mut Vec<u32>,
    ) {
        let n = positions.len();
        self.statics.clear();
        moving.clear();
        self.in_table.clear();
        self.in_table.resize(n, false);
        for (i, p) in positions.iter().enumerate() {
            if is_static(i) && p.is_finite() {
                self.statics.push(i as u32);
                self.in_table[i] = true;
            } else {
                moving.push(i as u32);
            }
        }
        self.table.build(
            positions,
            Some(&self.statics),
            radius,
            factor,
            cells.0,
            cells.1,
        );
        self.built = true;
        self.factor = factor;
        self.sorts += 1;
    }

    /// Appends the particles of the live slots, in slot order.
    pub fn live_order(&self, out: &mut Vec<u32>) {
        let t = &self.table;
        out.extend(
            t.order
                .iter()
                .enumerate()
                .filter(|&(k, _)| !t.is_dead(k))
                .map(|(_, &i)| i),
        );
    }

    /// The particles were reordered by the search's hint (`moving` particles first, then
    /// the live slots in order): the live slot of rank r now holds particle `moving + r`.
    pub fn renumber_after_hint(&mut self, moving: usize) {
        let t = &mut self.table;
        let mut next = moving as u32;
        for k in 0..t.len() {
            if !t.is_dead(k) {
                t.order[k] = next;
                next += 1;
            }
        }
    }
}
