// Walls that change gently (`solver/wall_relax.rs` on the CPU): every static particle's ψ
// (its pos.w) moves toward its target with the CPU's time constant PSI_RELAX_TIME (written in
// by the host) and snaps to it within a millionth, so a wall erosion changed does not jolt
// the water beside it; a wall at its target stays there exactly.
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> phase: array<u32>;
@group(0) @binding(3) var<storage, read> state: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let b = gid.x;
    if (b >= P.counts.x || !is_static(phase[b])) {
        return;
    }
    let goal = state[b].z;
    let psi = pos[b].w;
    let d = psi - goal;
    var next = goal;
    if (abs(d) > max(1e-6 * abs(goal), 1e-12)) {
        next = goal + d * exp(-P.gravity.w / PSI_RELAX_TIME);
    }
    pos[b] = vec4<f32>(pos[b].xyz, next);
}
