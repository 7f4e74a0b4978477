// Erosion, pass 3 (`sediment_transport` only; `erosion/transport.rs::gather_pass` on the
// CPU): every fluid and solid particle gathers the shares its givers send it,
// out_g · w / share_g, writing only its own entry.
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> phase: array<u32>;
@group(0) @binding(3) var<storage, read> cell_start: array<u32>;
@group(0) @binding(4) var<storage, read> cell_count: array<u32>;
@group(0) @binding(5) var<storage, read> sorted: array<u32>;
@group(0) @binding(6) var<storage, read> give: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> gain: array<f32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    let pi = phase[i];
    var sum = 0.0;
    if (pi == 0u || pi == 1u) {
        let h2 = P.fluid.x * P.fluid.x;
        let xi = pos[i].xyz;
        let ci = cell_coord(xi);
        for (var c = 0u; c < 27u; c = c + 1u) {
            let slots = cell_slots(ci, c);
            for (var s = slots.x; s < slots.y; s = s + 1u) {
                let g = sorted[s];
                let given = give[g];
                if (g == i || given.z <= 0.0) {
                    continue;
                }
                let d = xi - pos[g].xyz;
                let r2 = dot(d, d);
                if (r2 > 0.0 && r2 < h2) {
                    let w = share_weight(phase[g], pi, d, r2, h2);
                    if (w > 0.0) {
                        sum = sum + given.z * (w / given.y);
                    }
                }
            }
        }
    }
    gain[i] = sum;
}
