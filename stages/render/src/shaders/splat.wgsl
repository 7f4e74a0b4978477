// `splat`: one oriented disc per point, ray–plane intersection per fragment.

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
    let t = hit_disc(in.view_pos, in.center_radius.xyz, in.center_radius.w, in.normal);
    if (t < 0.0) {
        discard;
    }
    let p = in.view_pos * t;
    let z = depth_of(p);
    if (z < 0.0) {
        discard;
    }
    var out: FragOut;
    out.color = vec4<f32>(shade(in.color, in.normal, p), 1.0);
    out.depth = z;
    return out;
}
