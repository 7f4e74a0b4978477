// Shared by the two reductions of the step's figures: one lane's figures per workgroup slot,
// and the tree that folds them in a fixed order (so a result is the same on every run).
var<workgroup> v2s: array<f32, 256>;
var<workgroup> errs: array<f32, 256>;
var<workgroup> fluids: array<u32, 256>;
var<workgroup> bads: array<u32, 256>;

// Puts one lane's figures in its slot, folds the workgroup's, and returns them (in every
// lane): the largest squared speed, the summed density error and fluid count (f32 bits and
// u32 in xyz) and the lowest flagged particle (w).
fn fold(lid: u32, v2: f32, err: f32, fluid: u32, bad: u32) -> vec4<u32> {
    v2s[lid] = v2;
    errs[lid] = err;
    fluids[lid] = fluid;
    bads[lid] = bad;
    workgroupBarrier();
    for (var stride = 128u; stride > 0u; stride = stride / 2u) {
        if (lid < stride) {
            v2s[lid] = max(v2s[lid], v2s[lid + stride]);
            errs[lid] = errs[lid] + errs[lid + stride];
            fluids[lid] = fluids[lid] + fluids[lid + stride];
            bads[lid] = min(bads[lid], bads[lid + stride]);
        }
        workgroupBarrier();
    }
    return vec4<u32>(bitcast<u32>(v2s[0]), bitcast<u32>(errs[0]), fluids[0], bads[0]);
}
