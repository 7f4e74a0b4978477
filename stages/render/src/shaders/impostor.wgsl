// `sphere_impostor`: a ray–sphere intersection per fragment, shaded with the sphere's normal.

@vertex
fn vs_main(s: SplatIn, @builtin(vertex_index) vi: u32) -> SplatVOut {
    return bounding_quad(s, vi);
}

struct FragOut {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_main(in: SplatVOut) -> FragOut {
    let dir = in.view_pos;
    let c = in.center_radius.xyz;
    let r = in.center_radius.w;
    // |t·dir − c|² = r²  →  a t² − 2 b t + k = 0
    let a = dot(dir, dir);
    let b = dot(dir, c);
    let k = dot(c, c) - r * r;
    let disc = b * b - a * k;
    if (disc < 0.0) {
        discard;
    }
    let t = (b - sqrt(disc)) / a;
    if (t <= 0.0) {
        discard;
    }
    let p = dir * t;
    let z = depth_of(p);
    if (z < 0.0) {
        discard;
    }
    var out: FragOut;
    out.color = vec4<f32>(shade(in.color, (p - c) / r, p), 1.0);
    out.depth = z;
    return out;
}
