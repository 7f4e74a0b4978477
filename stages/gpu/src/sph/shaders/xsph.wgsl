// XSPH (Monaghan 1989) as a position correction: ε Σ (m_j/ρ̄_ij)(v_j − v_i) W_ij over fluid
// neighbours of a fluid particle, with the grid and densities of the last evaluation (at
// these positions); `xsph_apply` moves the particles by it. `forces::xsph_pass` on the CPU.
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> phase: array<u32>;
@group(0) @binding(4) var<storage, read> cell_start: array<u32>;
@group(0) @binding(5) var<storage, read> cell_count: array<u32>;
@group(0) @binding(6) var<storage, read> sorted: array<u32>;
@group(0) @binding(7) var<storage, read> rho_p: array<vec2<f32>>;
@group(0) @binding(8) var<storage, read_write> shift: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    if (phase[i] != 0u) {
        shift[i] = vec4<f32>(0.0);
        return;
    }
    let h = P.fluid.x;
    let h2 = h * h;
    let xi = pos[i].xyz;
    let vi = vel[i].xyz;
    let ri = rho_p[i].x;
    let ci = cell_coord(xi);
    var s = vec3<f32>(0.0);
    for (var c = 0u; c < 27u; c = c + 1u) {
        let slots = cell_slots(ci, c);
        for (var k = slots.x; k < slots.y; k = k + 1u) {
            let j = sorted[k];
            if (j == i || phase[j] != 0u) {
                continue;
            }
            let pj = pos[j];
            let d = xi - pj.xyz;
            let r2 = dot(d, d);
            if (r2 >= h2) {
                continue;
            }
            let w = density_w(sqrt(r2), h);
            s = s + (vel[j].xyz - vi) * (pj.w / (0.5 * (ri + rho_p[j].x)) * w);
        }
    }
    shift[i] = vec4<f32>(s * P.extra.z, 0.0);
}
