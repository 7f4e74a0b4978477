// `hq_splat` (Botsch, Hornung, Zwicker & Kobbelt 2005): three passes.
// 1. visibility: splats into the depth buffer, pushed back along the ray by an offset;
// 2. accumulation: every splat within the offset of the front surface adds its Gaussian-
//    weighted colour and normal (additive blending into float targets);
// 3. normalization: divide by the summed weight and shade once per pixel (deferred Phong).

@vertex
fn vs_main(s: SplatIn, @builtin(vertex_index) vi: u32) -> SplatVOut {
    return bounding_quad(s, vi);
}

@fragment
fn fs_visibility(in: SplatVOut) -> @builtin(frag_depth) f32 {
    let r = in.center_radius.w;
    let t = hit_disc(in.view_pos, in.center_radius.xyz, r, in.normal);
    if (t < 0.0) {
        discard;
    }
    let p = in.view_pos * t;
    if (depth_of(p) < 0.0) {
        discard;
    }
    let back = p + normalize(p) * (g.ray.z * r);
    return max(depth_of(back), depth_of(p));
}

struct Accum {
    // rgb: Σ w·colour, a: Σ w
    @location(0) color: vec4<f32>,
    // xyz: Σ w·normal (facing the eye), w: Σ w·view depth
    @location(1) normal: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_accumulate(in: SplatVOut) -> Accum {
    let c = in.center_radius.xyz;
    let r = in.center_radius.w;
    let t = hit_disc(in.view_pos, c, r, in.normal);
    if (t < 0.0) {
        discard;
    }
    let p = in.view_pos * t;
    let z = depth_of(p);
    if (z < 0.0) {
        discard;
    }
    let q = p - c;
    // Gaussian with σ = r/2, cut at the disc edge.
    let w = exp(-2.0 * dot(q, q) / (r * r));
    var n = in.normal;
    if (dot(n, -p) < 0.0) {
        n = -n;
    }
    var out: Accum;
    out.color = vec4<f32>(in.color * w, w);
    out.normal = vec4<f32>(n * w, -p.z * w);
    out.depth = z;
    return out;
}

@group(1) @binding(0) var acc_color: texture_2d<f32>;
@group(1) @binding(1) var acc_normal: texture_2d<f32>;

struct FullOut {
    @builtin(position) clip: vec4<f32>,
};

@vertex
fn vs_fullscreen(@builtin(vertex_index) vi: u32) -> FullOut {
    // One triangle covering the viewport.
    let x = f32((vi << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(vi & 2u) * 2.0 - 1.0;
    var out: FullOut;
    out.clip = vec4<f32>(x, y, 0.0, 1.0);
    return out;
}

@fragment
fn fs_normalize(in: FullOut) -> @location(0) vec4<f32> {
    let px = vec2<i32>(in.clip.xy);
    let a = textureLoad(acc_color, px, 0);
    if (a.w < 1e-6) {
        discard;
    }
    let nacc = textureLoad(acc_normal, px, 0);
    let depth = nacc.w / a.w;
    let ndc = vec2<f32>(in.clip.x / g.viewport.x * 2.0 - 1.0, 1.0 - in.clip.y / g.viewport.y * 2.0);
    let p = vec3<f32>(ndc.x * g.ray.x, ndc.y * g.ray.y, -1.0) * depth;
    var n = nacc.xyz;
    if (dot(n, n) < 1e-12) {
        n = -p;
    }
    return vec4<f32>(shade(a.xyz / a.w, n, p), 1.0);
}
