// Pass 4: add each block's offset, completing the cell-start table.
@group(0) @binding(1) var<storage, read_write> cell_start: array<u32>;
@group(0) @binding(2) var<storage, read> block_sums: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
    let i = gid.x;
    if (i < P.dims.w) {
        cell_start[i] = cell_start[i] + block_sums[wid.x];
    }
}
