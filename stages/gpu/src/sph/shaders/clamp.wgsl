// The clamp walls (and the backstop behind particle walls): a moving particle outside the
// domain is reflected back in, its normal velocity reversed and scaled by the restitution;
// the top stays open when the scene says so. `boundary::clamp` on the CPU.
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || !is_dynamic(phase[i])) {
        return;
    }
    var x = pos[i].xyz;
    var v = vel[i].xyz;
    let lo = P.domain_lo.xyz;
    let hi = P.domain_hi.xyz;
    let e = P.domain_lo.w;
    let open_top = P.domain_hi.w > 0.5;
    for (var axis = 0; axis < 3; axis = axis + 1) {
        let a = lo[axis];
        let b = hi[axis];
        if (x[axis] < a) {
            x[axis] = min(2.0 * a - x[axis], b);
            if (v[axis] < 0.0) {
                v[axis] = -e * v[axis];
            }
        } else if (x[axis] > b && !(open_top && axis == 1)) {
            x[axis] = max(2.0 * b - x[axis], a);
            if (v[axis] > 0.0) {
                v[axis] = -e * v[axis];
            }
        }
    }
    pos[i] = vec4<f32>(x, pos[i].w);
    vel[i] = vec4<f32>(v, vel[i].w);
}
