// Sediment grains (`solver/grains.rs` on the CPU): gravity less buoyancy, drag toward the
// Shepard-interpolated water velocity integrated exactly over the step (stable however short
// the relaxation time τp), and contact with static particles (no approach, Coulomb friction).
// Runs after `forces`, which leaves grains alone; writes only grains' accelerations.
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;
@group(0) @binding(4) var<storage, read> cell_start: array<u32>;
@group(0) @binding(5) var<storage, read> cell_count: array<u32>;
@group(0) @binding(6) var<storage, read> sorted: array<u32>;
@group(0) @binding(7) var<storage, read> rho_p: array<vec2<f32>>;
@group(0) @binding(8) var<storage, read_write> acc: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x || phase[i] != 2u) {
        return;
    }
    let h = P.fluid.x;
    let h2 = h * h;
    let dt = P.gravity.w;
    let g = P.gravity.xyz;
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    let ci = cell_coord(xi);
    var fill = 0.0;
    var flow = vec3<f32>(0.0);
    for (var c = 0u; c < 27u; c = c + 1u) {
        let slots = cell_slots(ci, c);
        for (var k = slots.x; k < slots.y; k = k + 1u) {
            let j = sorted[k];
            if (phase[j] != 0u) {
                continue;
            }
            let d = xi - pos[j].xyz;
            let r2 = dot(d, d);
            if (r2 >= h2) {
                continue;
            }
            let w = density_w(sqrt(r2), h) * (pos[j].w / rho_p[j].x);
            fill = fill + w;
            flow = flow + vel[j].xyz * w;
        }
    }
    let immersion = min(fill * P.grains.x, 1.0);
    let tau_p = P.grains.z;
    // dv/dt = g (1 − φ b) + φ (u − v)/τp, solved exactly over the step: v relaxes toward
    // its terminal velocity u + g (1 − φ b) τp/φ at the rate φ/τp.
    var v = vi + g * dt;
    if (immersion > 1e-3) {
        let water = flow / fill;
        let terminal = water + g * ((1.0 - immersion * P.grains.y) * tau_p / immersion);
        var keep = 0.0;
        if (tau_p > 0.0) {
            keep = exp(-immersion * dt / tau_p);
        }
        v = terminal + (vi - terminal) * keep;
    }
    let c2 = P.walls.w * P.walls.w;
    for (var c = 0u; c < 27u; c = c + 1u) {
        let slots = cell_slots(ci, c);
        for (var k = slots.x; k < slots.y; k = k + 1u) {
            let j = sorted[k];
            if (!is_static(phase[j])) {
                continue;
            }
            let d = xi - pos[j].xyz;
            let r2 = dot(d, d);
            if (r2 >= c2 || r2 <= 0.0 || r2 >= h2) {
                continue;
            }
            let n = d / sqrt(r2);
            let vn = dot(v, n);
            if (vn < 0.0) {
                v = v - n * vn;
                let vt = v - n * dot(v, n);
                let st = length(vt);
                if (st > 0.0) {
                    v = v - vt * (min(P.grains.w * -vn, st) / st);
                }
            }
        }
    }
    acc[i] = vec4<f32>((v - vi) / dt, 0.0);
}
