// The step's erosion figures, folded in a fixed tree (the same sums on every run): mass
// eroded and deposited (f32 bits) and particles detached and settled.
var<workgroup> eroded_s: array<f32, 256>;
var<workgroup> deposited_s: array<f32, 256>;
var<workgroup> detached_s: array<u32, 256>;
var<workgroup> settled_s: array<u32, 256>;

fn fold_erosion(lid: u32, eroded: f32, deposited: f32, detached: u32, settled: u32) -> vec4<u32> {
    eroded_s[lid] = eroded;
    deposited_s[lid] = deposited;
    detached_s[lid] = detached;
    settled_s[lid] = settled;
    workgroupBarrier();
    for (var stride = 128u; stride > 0u; stride = stride / 2u) {
        if (lid < stride) {
            eroded_s[lid] = eroded_s[lid] + eroded_s[lid + stride];
            deposited_s[lid] = deposited_s[lid] + deposited_s[lid + stride];
            detached_s[lid] = detached_s[lid] + detached_s[lid + stride];
            settled_s[lid] = settled_s[lid] + settled_s[lid + stride];
        }
        workgroupBarrier();
    }
    return vec4<u32>(
        bitcast<u32>(eroded_s[0]),
        bitcast<u32>(deposited_s[0]),
        detached_s[0],
        settled_s[0],
    );
}
