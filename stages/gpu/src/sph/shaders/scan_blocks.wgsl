// Pass 2: exclusive prefix sum of the cell counts within blocks of 256 cells; each block's
// total goes to block_sums.
@group(0) @binding(1) var<storage, read> cell_count: array<u32>;
@group(0) @binding(2) var<storage, read_write> cell_start: array<u32>;
@group(0) @binding(3) var<storage, read_write> block_sums: array<u32>;

var<workgroup> tmp: array<u32, 256>;

@compute @workgroup_size(256)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let i = gid.x;
    var v = 0u;
    if (i < P.dims.w) {
        v = cell_count[i];
    }
    tmp[lid.x] = v;
    workgroupBarrier();
    for (var off = 1u; off < 256u; off = off * 2u) {
        var add = 0u;
        if (lid.x >= off) {
            add = tmp[lid.x - off];
        }
        workgroupBarrier();
        tmp[lid.x] = tmp[lid.x] + add;
        workgroupBarrier();
    }
    if (i < P.dims.w) {
        cell_start[i] = tmp[lid.x] - v;
    }
    if (lid.x == 255u) {
        block_sums[wid.x] = tmp[255];
    }
}
