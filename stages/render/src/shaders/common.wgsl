// Shared by every splat shader: uniforms, per-splat inputs, the bounding quad and shading.
// `shade` is the twin of `shading::shade` in Rust; keep them identical.

struct Globals {
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
    // xyz: unit direction towards the key light in view space; w: key intensity.
    key: vec4<f32>,
    // headlight, ambient, specular, shininess.
    light: vec4<f32>,
    // x: tan(fov/2)·aspect, y: tan(fov/2), z: hq depth offset (× radius), w: unused.
    ray: vec4<f32>,
    // width, height, near, far.
    viewport: vec4<f32>,
};

@group(0) @binding(0) var<uniform> g: Globals;

struct SplatIn {
    @location(0) pos_radius: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) color: vec4<f32>,
};

struct SplatVOut {
    @builtin(position) clip: vec4<f32>,
    // A point of the quad in view space: the pixel's view ray passes through it.
    @location(0) view_pos: vec3<f32>,
    @location(1) @interpolate(flat) center_radius: vec4<f32>,
    @location(2) @interpolate(flat) normal: vec3<f32>,
    @location(3) @interpolate(flat) color: vec3<f32>,
};

// A camera-facing quad around the splat's bounding sphere, cut through its centre
// perpendicular to the ray from the eye: it contains the whole silhouette cone of the
// sphere, so it bounds the projection of the disc (or sphere) in every orientation.
fn bounding_quad(s: SplatIn, vi: u32) -> SplatVOut {
    var out: SplatVOut;
    let c = (g.view * vec4<f32>(s.pos_radius.xyz, 1.0)).xyz;
    let r = s.pos_radius.w;
    let n = normalize((g.view * vec4<f32>(s.normal.xyz, 0.0)).xyz);
    out.center_radius = vec4<f32>(c, r);
    out.normal = n;
    out.color = s.color.xyz;
    let d = length(c);
    if (d <= r * 1.001) {
        // The eye is inside the bounding sphere: emit a degenerate quad (no fragments).
        out.view_pos = c;
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0);
        return out;
    }
    let axis = c / d;
    var helper = vec3<f32>(0.0, 1.0, 0.0);
    if (abs(axis.y) > 0.9) {
        helper = vec3<f32>(1.0, 0.0, 0.0);
    }
    let u = normalize(cross(helper, axis));
    let v = cross(axis, u);
    let half = r * d / sqrt(d * d - r * r) * 1.01;
    let corner = vec2<f32>(f32(vi & 1u) * 2.0 - 1.0, f32(vi >> 1u) * 2.0 - 1.0);
    let q = c + (u * corner.x + v * corner.y) * half;
    out.view_pos = q;
    out.clip = g.proj * vec4<f32>(q, 1.0);
    return out;
}

// Depth in 0..1 of a view-space point, or a negative value when it is outside near..far.
fn depth_of(p: vec3<f32>) -> f32 {
    let clip = g.proj * vec4<f32>(p, 1.0);
    let z = clip.z / clip.w;
    if (-p.z < g.viewport.z || -p.z > g.viewport.w) {
        return -1.0;
    }
    return z;
}

// Ray parameter of the hit with the splat's plane along `dir`, or -1 for a miss (outside
// the disc, parallel or behind the eye). Hit point: dir * t.
fn hit_disc(dir: vec3<f32>, c: vec3<f32>, r: f32, n: vec3<f32>) -> f32 {
    let nd = dot(n, dir);
    if (abs(nd) < 1e-8) {
        return -1.0;
    }
    let t = dot(n, c) / nd;
    if (t <= 0.0) {
        return -1.0;
    }
    let q = dir * t - c;
    if (dot(q, q) > r * r) {
        return -1.0;
    }
    return t;
}

// Phong: ambient + key light + headlight, plus the key light's highlight; two-sided.
fn shade(base: vec3<f32>, n_in: vec3<f32>, p: vec3<f32>) -> vec3<f32> {
    let v = normalize(-p);
    var n = normalize(n_in);
    if (dot(n, v) < 0.0) {
        n = -n;
    }
    let l = g.key.xyz;
    let ndl = max(dot(n, l), 0.0);
    let ndv = max(dot(n, v), 0.0);
    let diffuse = g.light.y + g.key.w * ndl + g.light.x * ndv;
    var spec = 0.0;
    if (ndl > 0.0) {
        let r = reflect(-l, n);
        spec = g.light.z * g.key.w * pow(max(dot(r, v), 0.0), g.light.w);
    }
    return base * diffuse + vec3<f32>(spec);
}
