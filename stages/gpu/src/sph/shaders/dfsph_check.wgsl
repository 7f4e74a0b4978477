// One Jacobi iteration of a DFSPH solve, part 2: one workgroup folds the partial errors in a
// fixed order and decides, as the CPU does, whether the solve stops here (at least
// P.dfsph.z iterations, P.flags.w for the divergence solve, and a mean error within its
// bound, or P.dfsph.w iterations); else the
// iteration's kick follows and the count goes up. The state's words: DONE, ITERATIONS, the
// final mean ERROR (f32 bits), HIT_MAX. A solve that stops zeroes the workgroup counts of
// its remaining rate and kick dispatches (armed by `dfsph_warm`), so the rounds encoded
// after it cost nothing.
@group(0) @binding(1) var<storage, read> partials: array<vec2<f32>>;
@group(0) @binding(2) var<storage, read_write> state: array<u32>;
@group(0) @binding(3) var<storage, read_write> args: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(local_invocation_index) lid: u32) {
    let base = SLOT * 8u;
    if (state[base + DONE] != 0u) {
        return;
    }
    let groups = (P.counts.x + 255u) / 256u;
    var err = 0.0;
    var count = 0.0;
    for (var k = lid; k < groups; k = k + 256u) {
        err = err + partials[k].x;
        count = count + partials[k].y;
    }
    let total = fold_errors(lid, err, count);
    if (lid != 0u) {
        return;
    }
    let mean = total.x / max(total.y, 1.0);
    let bound = select(P.dfsph.x, P.dfsph.y, SOLVE == 1u);
    let iterations = state[base + ITERATIONS];
    let max_iterations = u32(P.dfsph.w);
    let least = select(u32(P.dfsph.z), P.flags.w, SOLVE == 1u);
    if (SOLVE == 2u) {
        // IISPH: a residual that grew halves ω for the iterations after (`solver/iisph.rs`).
        let grew = iterations > 0u && mean > bitcast<f32>(state[base + LAST]);
        if (grew && state[base + HALVINGS] < 4u) {
            state[base + HALVINGS] = state[base + HALVINGS] + 1u;
        }
        state[base + LAST] = bitcast<u32>(mean);
    }
    if ((iterations >= least && mean <= bound) || iterations >= max_iterations) {
        state[base + DONE] = 1u;
        state[base + ERROR] = bitcast<u32>(mean);
        state[base + HIT_MAX] = u32(iterations >= max_iterations);
        args[0] = 0u;
        args[6] = 0u;
    } else {
        state[base + ITERATIONS] = iterations + 1u;
    }
}
