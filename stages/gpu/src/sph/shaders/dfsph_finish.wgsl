// The end of a DFSPH step: each moving particle's pressure for output, from the density
// solve's stiffness (the momentum form: p_i = κ_i ρ_i²/ρ0), and that stiffness kept for the
// next step's warm start as it is (κ does not depend on dt; the divergence solve starts
// cold).
@group(0) @binding(1) var<storage, read> phase: array<u32>;
@group(0) @binding(2) var<storage, read_write> rho_p: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> kappa: array<f32>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    let k = kappa[i];
    if (is_dynamic(phase[i])) {
        let rho = rho_p[i].x;
        rho_p[i] = vec2<f32>(rho, k * rho * rho / P.fluid.y);
    }
}
