// Shared by DFSPH's solve passes (rate, check, kick): the words of one solve's state in
// `dfsph_state` (eight per solve: density, then divergence), and the workgroup fold of the
// errors and particle counts, in a fixed order so a result is the same on every run.
const DONE: u32 = 0u;
const ITERATIONS: u32 = 1u;
const ERROR: u32 = 2u;
const HIT_MAX: u32 = 3u;
// IISPH's: the last iteration's mean residual (f32 bits) and how often ω was halved since
// (a residual that grows halves it, at most four times, as on the CPU).
const LAST: u32 = 4u;
const HALVINGS: u32 = 5u;

var<workgroup> errs: array<f32, 256>;
var<workgroup> counts: array<f32, 256>;

// Puts one lane's summed error and count in its slot and returns the workgroup's totals (in
// every lane).
fn fold_errors(lid: u32, err: f32, count: f32) -> vec2<f32> {
    errs[lid] = err;
    counts[lid] = count;
    workgroupBarrier();
    for (var stride = 128u; stride > 0u; stride = stride / 2u) {
        if (lid < stride) {
            errs[lid] = errs[lid] + errs[lid + stride];
            counts[lid] = counts[lid] + counts[lid + stride];
        }
        workgroupBarrier();
    }
    return vec2<f32>(errs[0], counts[0]);
}
