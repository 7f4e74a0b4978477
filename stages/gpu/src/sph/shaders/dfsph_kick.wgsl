// One Jacobi iteration of a DFSPH solve, part 3 (also the warm start's kick): the pressure
// acceleration of the increments δ applied to the velocities,
// v_i −= dt (Σ_j V_j (δ_i + δ_j) ∇W_ij + Σ_b V_b δ_i ∇W_ib), and δ added to the solve's
// stiffness κ. Nothing runs once the solve has converged.
@group(0) @binding(6) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> delta: array<f32>;
@group(0) @binding(8) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(9) var<storage, read> state: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || state[SLOT * 8u + DONE] != 0u || phase[i] != 0u) {
        return;
    }
    let di = delta[i];
    let xi = pos[i].xyz;
    let ci = cell_coord(xi);
    var a = vec3<f32>(0.0);
    for (var c = 0u; c < 27u; c = c + 1u) {
        let slots = cell_slots(ci, c);
        for (var k = slots.x; k < slots.y; k = k + 1u) {
            let j = sorted[k];
            var dj = 0.0;
            if (is_dynamic(phase[j])) {
                dj = delta[j];
            }
            a = a + vol_grad(xi - pos[j].xyz, j) * (di + dj);
        }
    }
    let dt = P.gravity.w;
    vel[i] = vec4<f32>(vel[i].xyz - a * dt, vel[i].w);
    kappa[i] = kappa[i] + di;
}
