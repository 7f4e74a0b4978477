// Walls after erosion changed them (`solver/wall_relax.rs`, `Engine::retarget_psi` on the
// CPU): in a step that detached or deposited particles (the erosion figures say so, on the
// device), every static particle's Akinci weight ψ_b = κ ρ0 / Σ_k W_bk over its static
// neighbours (itself included; κ the calibrated wall weight for wall layers, 1 for solids)
// becomes the goal its pos.w relaxes toward. Other steps leave the targets alone.
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> phase: array<u32>;
@group(0) @binding(3) var<storage, read> cell_start: array<u32>;
@group(0) @binding(4) var<storage, read> cell_count: array<u32>;
@group(0) @binding(5) var<storage, read> sorted: array<u32>;
@group(0) @binding(6) var<storage, read> figures: array<vec4<u32>>;
@group(0) @binding(7) var<storage, read_write> state: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let b = gid.x;
    let changed = figures[0].z + figures[0].w;
    if (b >= P.counts.x || changed == 0u || !is_static(phase[b])) {
        return;
    }
    let h = P.fluid.x;
    let h2 = h * h;
    let xb = pos[b].xyz;
    let ci = cell_coord(xb);
    var sum = 0.0;
    for (var c = 0u; c < 27u; c = c + 1u) {
        let slots = cell_slots(ci, c);
        for (var s = slots.x; s < slots.y; s = s + 1u) {
            let k = sorted[s];
            if (!is_static(phase[k])) {
                continue;
            }
            let d = xb - pos[k].xyz;
            let r2 = dot(d, d);
            if (r2 < h2) {
                sum = sum + density_w(sqrt(r2), h);
            }
        }
    }
    var kappa = 1.0;
    if (phase[b] == 3u) {
        kappa = P.walls.y;
    }
    var goal = 0.0;
    if (sum > 0.0) {
        goal = kappa * P.fluid.y / sum;
    }
    state[b].z = goal;
}
