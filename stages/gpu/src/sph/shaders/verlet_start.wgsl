// Velocity Verlet, before the evaluation: x ← x + v·dt + ½a·dt², the predicted v* ← v + a·dt,
// and a kept for the correction.
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;
@group(0) @binding(4) var<storage, read> acc: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> acc0: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || !is_dynamic(phase[i])) {
        return;
    }
    let dt = P.gravity.w;
    let a = acc[i].xyz;
    acc0[i] = vec4<f32>(a, 0.0);
    pos[i] = vec4<f32>(pos[i].xyz + vel[i].xyz * dt + a * (0.5 * dt * dt), pos[i].w);
    vel[i] = vec4<f32>(vel[i].xyz + a * dt, vel[i].w);
}
