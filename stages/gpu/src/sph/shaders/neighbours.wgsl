// Shared by every pass that sums over neighbours: the 27 cells around a particle's cell, in
// one fixed order (x fastest, then y, then z), so every sum runs in the same order on every
// run. Reads the grid's `cell_start` and `cell_count`, which those passes bind.

// The slots [x, y) in `sorted` of cell `c` (0..27) of the 3×3×3 block around cell `ci`;
// empty outside the grid.
fn cell_slots(ci: vec3<i32>, c: u32) -> vec2<u32> {
    let cc = ci + vec3<i32>(i32(c % 3u) - 1, i32((c / 3u) % 3u) - 1, i32(c / 9u) - 1);
    if (!in_grid(cc)) {
        return vec2<u32>(0u, 0u);
    }
    let id = cell_id(cc);
    let s = cell_start[id];
    return vec2<u32>(s, s + cell_count[id]);
}
