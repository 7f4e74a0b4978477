// DFSPH's factor of every moving particle at the current lists:
// α_i = 1 / (|Σ_j V_j ∇W_ij|² + Σ_j moving |V_j ∇W_ij|²), 0 where it has too few neighbours.
@group(0) @binding(6) var<storage, read_write> factor: array<f32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    if (phase[i] != 0u) {
        factor[i] = 0.0;
        return;
    }
    let xi = pos[i].xyz;
    let ci = cell_coord(xi);
    var sum = vec3<f32>(0.0);
    var sq = 0.0;
    for (var c = 0u; c < 27u; c = c + 1u) {
        let slots = cell_slots(ci, c);
        for (var k = slots.x; k < slots.y; k = k + 1u) {
            let j = sorted[k];
            let g = vol_grad(xi - pos[j].xyz, j);
            sum = sum + g;
            if (is_dynamic(phase[j])) {
                sq = sq + dot(g, g);
            }
        }
    }
    let den = dot(sum, sum) + sq;
    factor[i] = select(0.0, 1.0 / den, den > 1e-6);
}
