// The integrator's part before the evaluation, for every scheme the GPU runs (the host sets
// the coefficients in P.scheme): x ← x + (v + q·a·dt)·dt, v ← v + k·a·dt, with the
// accelerations of the last evaluation (at these positions); velocity Verlet keeps a.
//   symplectic Euler: q = 1, k = 1 (x moves with the new v);
//   leapfrog (kick–drift): q = ½, k = ½;
//   velocity Verlet: q = ½, k = 1 (x ← x + v·dt + ½a·dt², the predicted v* = v + a·dt).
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
    let v = vel[i].xyz;
    if (P.scheme.w > 0.0) {
        acc0[i] = vec4<f32>(a, 0.0);
    }
    pos[i] = vec4<f32>(pos[i].xyz + (v + a * (dt * P.scheme.x)) * dt, pos[i].w);
    vel[i] = vec4<f32>(v + a * (dt * P.scheme.y), vel[i].w);
}
