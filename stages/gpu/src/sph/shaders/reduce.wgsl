// The step's figures, part 1: per workgroup of 256 particles, the largest squared speed of a
// moving particle, the sum of |ρ − ρ0|/ρ0 and the count over fluid particles, and the lowest
// index of a particle the blow-up guard would stop at (not finite, or faster than
// sph.max_speed), folded by `reduce_common.wgsl`'s tree.
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;
@group(0) @binding(4) var<storage, read> rho_p: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read_write> partials: array<vec4<u32>>;

const NONE: u32 = 0xffffffffu;

fn finite(x: f32) -> bool {
    return x == x && abs(x) <= 3.0e38;
}

fn finite3(v: vec3<f32>) -> bool {
    return finite(v.x) && finite(v.y) && finite(v.z);
}

@compute @workgroup_size(256)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let i = gid.x;
    var v2 = 0.0;
    var err = 0.0;
    var fluid = 0u;
    var bad = NONE;
    if (i < P.counts.x && is_dynamic(phase[i])) {
        let x = pos[i].xyz;
        let v = vel[i].xyz;
        let limit = P.extra.w;
        if (!finite3(x) || !finite3(v) || dot(v, v) > limit * limit) {
            bad = i;
        } else {
            v2 = dot(v, v);
        }
        if (phase[i] == 0u) {
            let rest = P.fluid.y;
            err = abs(rho_p[i].x - rest) / rest;
            fluid = 1u;
        }
    }
    let folded = fold(lid, v2, err, fluid, bad);
    if (lid == 0u) {
        partials[wid.x] = folded;
    }
}
