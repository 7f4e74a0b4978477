// Pass 5: particle indices by cell, in the order the count pass ranked them (counting sort,
// part 2; `sort_cells` then orders each cell by index).
@group(0) @binding(1) var<storage, read> cell_of: array<u32>;
@group(0) @binding(2) var<storage, read> rank: array<u32>;
@group(0) @binding(3) var<storage, read> cell_start: array<u32>;
@group(0) @binding(4) var<storage, read_write> scattered: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    scattered[cell_start[cell_of[i]] + rank[i]] = i;
}
