// The integrator's part after the evaluation (leapfrog and velocity Verlet; the host sets
// P.scheme): v ← v + (c·a′ − w·a)·dt, with a′ the new accelerations and a the kept ones.
//   leapfrog (the last kick): c = ½, w = 0;
//   velocity Verlet: c = ½, w = ½ (from the predicted v*, so a reflection by the clamp walls
//   is kept, as on the CPU).
@group(0) @binding(1) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> phase: array<u32>;
@group(0) @binding(3) var<storage, read> acc: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> acc0: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || !is_dynamic(phase[i])) {
        return;
    }
    let dt = P.gravity.w;
    var kick = acc[i].xyz * P.scheme.z;
    if (P.scheme.w > 0.0) {
        // acc0 has room for every particle only under velocity Verlet.
        kick = kick - acc0[i].xyz * P.scheme.w;
    }
    vel[i] = vec4<f32>(vel[i].xyz + kick * dt, vel[i].w);
}
