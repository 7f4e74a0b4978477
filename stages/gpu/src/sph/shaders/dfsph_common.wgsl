// Shared by DFSPH's neighbour passes (Bender & Koschier 2015, 2017; `solver/dfsph.rs` on the
// CPU): the particle and grid bindings they all read, the solve each variant serves, and the
// volume-weighted gradient every sum is built from. Densities are normalized (ρ/ρ0) and a
// neighbour's volume is V_j = m_j/ρ0 (moving) or ψ_j/ρ0 (static, Akinci), both in pos.w / ρ0.
@group(0) @binding(1) var<storage, read> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> phase: array<u32>;
@group(0) @binding(3) var<storage, read> cell_start: array<u32>;
@group(0) @binding(4) var<storage, read> cell_count: array<u32>;
@group(0) @binding(5) var<storage, read> sorted: array<u32>;

// V_j ∇W_ij of neighbour j at offset d = x_i − x_j from a fluid particle i; grains
// (sediment) are outside the fluid's sums, as on the CPU.
fn vol_grad(d: vec3<f32>, j: u32) -> vec3<f32> {
    let r2 = dot(d, d);
    let h = P.fluid.x;
    if (r2 >= h * h || r2 < 1e-18 || phase[j] == 2u) {
        return vec3<f32>(0.0);
    }
    return density_grad_w(d, h) * (pos[j].w / P.fluid.y);
}
