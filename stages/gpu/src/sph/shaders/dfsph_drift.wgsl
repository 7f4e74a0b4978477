// DFSPH's drift: x ← x + dt·v with the velocities the constant-density solve left.
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || !is_dynamic(phase[i])) {
        return;
    }
    pos[i] = vec4<f32>(pos[i].xyz + vel[i].xyz * P.gravity.w, pos[i].w);
}
