// Splat instances straight from the wgpu solver's particle buffers, for drawing a simulation
// where it runs. The twin of `colouring::splats_from_frame_facing` for the looks a device
// can draw (phase, speed, pressure and density colourings; walls shown or hidden); keep the
// two in step. Differences, by necessity: the device has no colour-field normals, so every
// fluid and sediment splat faces the eye; a particle not drawn gets radius 0 (no fragments).

struct Look {
    // xyz: the eye (world space); w: the splat radius.
    eye: vec4<f32>,
    // x, y: the colour range when fixed; z: the field (0 phase, 1 speed, 2 pressure,
    // 3 density); w: 1 when the range comes from the particles (`range_main`), else 0.
    range: vec4<f32>,
    // x: the chunk's first particle; y: particles in the chunk; z: 1 to draw walls;
    // w: particles in all.
    counts: vec4<u32>,
    fluid: vec4<f32>,
    solid: vec4<f32>,
    sediment: vec4<f32>,
    boundary: vec4<f32>,
    // Viridis at t = 0, 0.1, ..., 1 (sRGB; interpolated, then linearized, as in Rust).
    viridis: array<vec4<f32>, 11>,
};

struct Instance {
    pos_radius: vec4<f32>,
    normal: vec4<f32>,
    color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> look: Look;
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;
@group(0) @binding(4) var<storage, read> rho_p: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read> normal: array<vec4<f32>>;
// Order-preserving keys of the drawn values' minimum and maximum.
@group(0) @binding(6) var<storage, read_write> bounds: array<atomic<u32>, 2>;
@group(0) @binding(7) var<storage, read_write> splats: array<Instance>;

const SOLID: u32 = 1u;
const SEDIMENT: u32 = 2u;
const BOUNDARY: u32 = 3u;
const BIG: f32 = 3.0e38;

fn finite(x: f32) -> bool {
    return x == x && abs(x) <= BIG;
}

fn finite3(v: vec3<f32>) -> bool {
    return finite(v.x) && finite(v.y) && finite(v.z);
}

fn is_dynamic(ph: u32) -> bool {
    return ph == 0u || ph == SEDIMENT;
}

fn drawn(i: u32) -> bool {
    if (phase[i] == BOUNDARY && look.counts.z == 0u) {
        return false;
    }
    return finite3(pos[i].xyz);
}

fn field(i: u32) -> f32 {
    let f = u32(look.range.z);
    if (f == 1u) {
        return length(vel[i].xyz);
    }
    if (f == 2u) {
        return rho_p[i].y;
    }
    return rho_p[i].x;
}

fn colored(i: u32) -> bool {
    return look.range.z > 0.5 && is_dynamic(phase[i]);
}

// A float's bits as an unsigned key with the same order, so atomicMin/Max order floats.
fn key(v: f32) -> u32 {
    let b = bitcast<u32>(v);
    if ((b & 0x80000000u) != 0u) {
        return ~b;
    }
    return b | 0x80000000u;
}

fn unkey(k: u32) -> f32 {
    if ((k & 0x80000000u) != 0u) {
        return bitcast<f32>(k & 0x7fffffffu);
    }
    return bitcast<f32>(~k);
}

// The range of the colouring field over every drawn, coloured particle.
@compute @workgroup_size(256)
fn range_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= look.counts.w || !drawn(i) || !colored(i)) {
        return;
    }
    let v = field(i);
    if (!finite(v)) {
        return;
    }
    atomicMin(&bounds[0], key(v));
    atomicMax(&bounds[1], key(v));
}

// `shading::srgb_to_linear`.
fn srgb_to_linear(c: f32) -> f32 {
    if (c <= 0.04045) {
        return c / 12.92;
    }
    return pow((c + 0.055) / 1.055, 2.4);
}

// `colormap::viridis`.
fn viridis(t_in: f32) -> vec3<f32> {
    var t = 0.0;
    if (t_in == t_in) {
        t = clamp(t_in, 0.0, 1.0);
    }
    let x = t * 10.0;
    let i = min(u32(floor(x)), 9u);
    let f = x - f32(i);
    let c = mix(look.viridis[i].xyz, look.viridis[i + 1u].xyz, f);
    return vec3<f32>(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z));
}

fn normalize_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let l = length(v);
    if (l > 0.0 && finite(l)) {
        return v / l;
    }
    return fallback;
}

// One instance per particle of the chunk.
@compute @workgroup_size(256)
fn splat_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let k = id.x;
    if (k >= look.counts.y) {
        return;
    }
    let i = look.counts.x + k;
    var s: Instance;
    if (!drawn(i)) {
        s.pos_radius = vec4<f32>(0.0, 0.0, 0.0, 0.0);
        s.normal = vec4<f32>(0.0, 0.0, 1.0, 0.0);
        s.color = vec4<f32>(0.0, 0.0, 0.0, 1.0);
        splats[k] = s;
        return;
    }
    let p = pos[i].xyz;
    let ph = phase[i];
    let facing = normalize_or(look.eye.xyz - p, vec3<f32>(0.0, 0.0, 1.0));
    var n = facing;
    if (!is_dynamic(ph)) {
        n = normalize_or(normal[i].xyz, facing);
    }
    var c = look.fluid.xyz;
    if (ph == SOLID) {
        c = look.solid.xyz;
    } else if (ph == SEDIMENT) {
        c = look.sediment.xyz;
    } else if (ph == BOUNDARY) {
        c = look.boundary.xyz;
    }
    if (colored(i)) {
        var lo = look.range.x;
        var hi = look.range.y;
        if (look.range.w > 0.5) {
            let a = atomicLoad(&bounds[0]);
            let b = atomicLoad(&bounds[1]);
            lo = 0.0;
            hi = 0.0;
            if (a <= b) {
                lo = unkey(a);
                hi = unkey(b);
            }
            if (u32(look.range.z) == 1u) {
                lo = 0.0;
            }
        }
        var span = 1.0;
        if (hi > lo) {
            span = hi - lo;
        }
        c = viridis((field(i) - lo) / span);
    }
    s.pos_radius = vec4<f32>(p, look.eye.w);
    s.normal = vec4<f32>(n, 0.0);
    s.color = vec4<f32>(c, 1.0);
    splats[k] = s;
}
