// Puts each cell's particles in index order (counting sort, part 3). The count pass ranks
// particles by atomics, in whatever order the threads ran, and the scatter writes them in
// that order into `scattered`; here every particle counts the particles of its own cell
// with a lower index and takes that place in `sorted`. Nothing is rewritten in place, so
// the result is the same whatever order the threads run in, and every neighbour loop then
// visits the same particles in the same order on every run: a seed gives the same bits on
// the same adapter.
@group(0) @binding(1) var<storage, read> cell_of: array<u32>;
@group(0) @binding(2) var<storage, read> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read> cell_count: array<u32>;
@group(0) @binding(4) var<storage, read> scattered: array<u32>;
@group(0) @binding(5) var<storage, read_write> sorted: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    let c = cell_of[i];
    let s = cell_start[c];
    let e = s + cell_count[c];
    var below = 0u;
    for (var k = s; k < e; k = k + 1u) {
        below = below + u32(scattered[k] < i);
    }
    sorted[s + below] = i;
}
