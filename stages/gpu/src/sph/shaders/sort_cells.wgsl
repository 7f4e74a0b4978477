// Orders each cell's slice of `sorted` by particle index (insertion sort; a cell holds a few
// dozen particles at most). The count pass ranks particles by atomics, in whatever order the
// threads ran; after this every neighbor loop visits the same particles in the same order on
// every run, so a seed gives the same bits on the same adapter.
@group(0) @binding(1) var<storage, read> cell_start: array<u32>;
@group(0) @binding(2) var<storage, read> cell_count: array<u32>;
@group(0) @binding(3) var<storage, read_write> sorted: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let c = gid.x;
    if (c >= P.dims.w) {
        return;
    }
    let s = cell_start[c];
    let e = s + cell_count[c];
    for (var a = s + 1u; a < e; a = a + 1u) {
        let key = sorted[a];
        var b = a;
        while (b > s && sorted[b - 1u] > key) {
            sorted[b] = sorted[b - 1u];
            b = b - 1u;
        }
        sorted[b] = key;
    }
}
