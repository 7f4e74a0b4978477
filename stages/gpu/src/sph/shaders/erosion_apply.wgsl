// Erosion, pass 4 (`shear_threshold.rs` and `sediment_transport.rs::apply` on the CPU): books
// every particle's gives and gains and changes phases, writing only its own entries, then
// folds the step's figures per workgroup. Under `shear_threshold` nothing is given or
// gained: a solid spends erodible mass and, when none is left, detaches whole.
// - A solid gains what was deposited on it and loses what it sent into suspension; when it
//   has spent all its erodible mass (and gained none) it detaches: a grain at rest that
//   keeps its mass, its ψ gone (pos.w is its mass again).
// - A fluid particle's carried sediment changes by its gain less its give.
// - A grain that rested on the bed for the rest time deposits: a solid again, at rest, fully
//   erodible, with a ψ that grows from 0 (`psi_relax.wgsl`) and a new surface (depth 0).
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> phase: array<u32>;
@group(0) @binding(4) var<storage, read_write> state: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> give: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read> gain: array<f32>;
@group(0) @binding(7) var<storage, read_write> partials: array<vec4<u32>>;

@compute @workgroup_size(256)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let i = gid.x;
    var eroded = 0.0;
    var deposited = 0.0;
    var detached = 0u;
    var settled = 0u;
    if (i < P.counts.x) {
        let transport = P.erosion_flags.x == 2u;
        let ph = phase[i];
        let g = give[i];
        var st = state[i];
        var out = 0.0;
        var got = 0.0;
        if (transport) {
            out = g.z;
            got = gain[i];
        }
        if (ph == 1u) {
            let spent = g.x;
            if (spent > 0.0 || got > 0.0) {
                let left = st.y;
                st.x = st.x + got - out;
                eroded = out;
                deposited = got;
                if (spent > 0.0 && spent >= left && got <= 0.0) {
                    eroded = eroded + st.x;
                    detached = 1u;
                    phase[i] = 2u;
                    st.y = 0.0;
                    pos[i] = vec4<f32>(pos[i].xyz, st.x);
                    vel[i] = vec4<f32>(0.0);
                } else {
                    st.y = max(left - spent, 0.0) + got;
                }
            }
        } else if (ph == 0u && transport) {
            if (out > 0.0 || got > 0.0) {
                st.y = st.y + got - out;
            }
        } else if (ph == 2u && transport) {
            let rest = g.w;
            if (rest < 0.0) {
                st.y = 0.0;
            } else if (rest >= P.erosion.w) {
                deposited = st.x;
                settled = 1u;
                phase[i] = 1u;
                st.y = st.x;
                st.w = 0.0;
                pos[i] = vec4<f32>(pos[i].xyz, 0.0);
                vel[i] = vec4<f32>(0.0);
            } else {
                st.y = rest;
            }
        }
        state[i] = st;
    }
    let folded = fold_erosion(lid, eroded, deposited, detached, settled);
    if (lid == 0u) {
        partials[wid.x] = folded;
    }
}
