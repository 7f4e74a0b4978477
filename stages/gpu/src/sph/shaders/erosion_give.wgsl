// Erosion, pass 2 (`sediment_transport` only; `erosion/transport.rs::give_pass` on the CPU):
// what every particle gives away this step and the sum of its receivers' weights, so the
// gather pass can share it out without races. give = (spent, share, out, rest):
// - a solid sends the suspended fraction of what it spent to its fluid neighbours;
// - a fluid particle carrying more than its capacity K_c·|v|·m lets the excess settle at
//   w_s: to the solids it touches and the fluid below it, a share f = w_s·dt / D of it
//   (D the receivers' mean descent, so the excess's centre sinks at w_s);
// - a grain slower than the deposition speed that lies on the bed (a solid below it within
//   the contact distance, or a wall if allowed) has rested rest = (time so far) + dt; else
//   rest = −1.
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;
@group(0) @binding(4) var<storage, read> cell_start: array<u32>;
@group(0) @binding(5) var<storage, read> cell_count: array<u32>;
@group(0) @binding(6) var<storage, read> sorted: array<u32>;
@group(0) @binding(7) var<storage, read> state: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> give: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    let h = P.fluid.x;
    let h2 = h * h;
    let dt = P.gravity.w;
    let spacing = P.erosion.x;
    let dn = down();
    let g = give[i];
    let ph = phase[i];
    var share = 0.0;
    var out = 0.0;
    var rest = -1.0;
    let xi = pos[i].xyz;
    let ci = cell_coord(xi);
    if (ph == 1u) {
        share = g.y;
        if (g.x > 0.0 && g.y > 0.0) {
            out = P.erosion.z * g.x;
        }
    } else if (ph == 0u) {
        let carried = state[i].y;
        let excess = carried - P.transport.x * length(vel[i].xyz) * state[i].x;
        if (carried > 0.0 && excess > 0.0) {
            var sum = 0.0;
            var descent = 0.0;
            for (var c = 0u; c < 27u; c = c + 1u) {
                let slots = cell_slots(ci, c);
                for (var s = slots.x; s < slots.y; s = s + 1u) {
                    let k = sorted[s];
                    if (k == i) {
                        continue;
                    }
                    let d = pos[k].xyz - xi;
                    let r2 = dot(d, d);
                    if (r2 > 0.0 && r2 < h2) {
                        let w = share_weight(0u, phase[k], d, r2, h2);
                        sum = sum + w;
                        descent = descent + w * max(dot(d, dn), 0.0);
                    }
                }
            }
            if (sum > 0.0) {
                let mean_descent = descent / sum;
                var depth = spacing;
                if (mean_descent > 1e-3 * spacing) {
                    depth = mean_descent;
                }
                share = sum;
                out = excess * min(P.transport.y * dt / depth, 1.0);
            }
        }
    } else if (ph == 2u && length(vel[i].xyz) < P.transport.z) {
        let c2 = P.transport.w * P.transport.w;
        let walls = P.erosion_flags.z == 1u;
        let no_gravity = all(dn == vec3<f32>(0.0));
        var touching = false;
        for (var c = 0u; c < 27u; c = c + 1u) {
            let slots = cell_slots(ci, c);
            for (var s = slots.x; s < slots.y; s = s + 1u) {
                let k = sorted[s];
                let pk = phase[k];
                if (k == i || !is_static(pk)) {
                    continue;
                }
                let d = pos[k].xyz - xi;
                let r2 = dot(d, d);
                let bed = pk == 1u || walls;
                // Resting means lying on something: the contact lies below the grain.
                let under = dot(d, dn) >= 0.3 * sqrt(r2) || no_gravity;
                touching = touching || (bed && under && r2 < c2);
            }
        }
        if (touching) {
            rest = max(state[i].y, 0.0) + dt;
        }
    }
    give[i] = vec4<f32>(g.x, share, out, rest);
}
