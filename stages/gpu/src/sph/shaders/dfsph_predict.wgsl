// DFSPH's velocity prediction: v* = v + dt·a with the non-pressure accelerations (the
// forces pass with pressure left out, P.flags.x == 1).
@group(0) @binding(1) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> phase: array<u32>;
@group(0) @binding(3) var<storage, read> acc: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || !is_dynamic(phase[i])) {
        return;
    }
    vel[i] = vec4<f32>(vel[i].xyz + acc[i].xyz * P.gravity.w, vel[i].w);
}
