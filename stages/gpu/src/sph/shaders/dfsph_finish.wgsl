// The end of a DFSPH step: each moving particle's pressure, from the stiffnesses of both
// solves (the momentum form: p_i = (κ_i + κ^v_i) ρ_i²/ρ0), as the CPU writes it: both push
// the particle over the step with the same kick (from κ alone most of the CPU's tank's
// layers read low, its first above the floor by 1.82 % of ρ0 g H). The density solve's κ
// stays for the next step's warm start as it is (κ does not depend on dt); the divergence
// solve starts cold, and its κ^v reads zeros when it is off.
@group(0) @binding(1) var<storage, read> phase: array<u32>;
@group(0) @binding(2) var<storage, read_write> rho_p: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(4) var<storage, read_write> kappa_v: array<f32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    let k = kappa[i] + kappa_v[i];
    if (is_dynamic(phase[i])) {
        let rho = rho_p[i].x;
        rho_p[i] = vec2<f32>(rho, k * rho * rho / P.fluid.y);
    }
}
