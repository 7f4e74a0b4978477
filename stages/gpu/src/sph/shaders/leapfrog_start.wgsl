// Kick–drift–kick leapfrog, before the evaluation: v ← v + ½a·dt, x ← x + v·dt.
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;
@group(0) @binding(4) var<storage, read> acc: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || !is_dynamic(phase[i])) {
        return;
    }
    let dt = P.gravity.w;
    let v = vel[i].xyz + acc[i].xyz * (0.5 * dt);
    vel[i] = vec4<f32>(v, vel[i].w);
    pos[i] = vec4<f32>(pos[i].xyz + v * dt, pos[i].w);
}
