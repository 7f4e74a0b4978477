// One Jacobi iteration of an implicit solve, part 1 (SOLVE 0: DFSPH's constant density, 1:
// its divergence, 2: IISPH's constant density): the normalized density rate
// r_i = Σ_j V_j (v_i − v_j)·∇W_ij under the current velocities, the error it leaves
// (density: max(ρ_i/ρ0 + dt r_i − 1, 0); divergence: max(r_i, 0) where the fluid is dense),
// the stiffness increment δ_i = error·α_i/dt² (or /dt), and the workgroup's summed error and
// particle count for `dfsph_check`. IISPH's relaxed Jacobi works on the signed error
// e_i = ρ_i/ρ0 + dt r_i − 1: δ_i = max(κ_i + ω e_i α_i/dt², 0) − κ_i (ω = P.dfsph.y, halved
// for each growth of the residual `dfsph_check` counted), its
// error |e_i| where κ_i > 0 and max(e_i, 0) elsewhere, as `solver/iisph.rs` on the CPU.
// Nothing runs once the solve has converged.
@group(0) @binding(6) var<storage, read> vel: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read> rho_p: array<vec2<f32>>;
@group(0) @binding(8) var<storage, read> factor: array<f32>;
@group(0) @binding(9) var<storage, read_write> delta: array<f32>;
@group(0) @binding(10) var<storage, read_write> partials: array<vec2<f32>>;
@group(0) @binding(11) var<storage, read> state: array<u32>;
@group(0) @binding(12) var<storage, read> kappa: array<f32>;

@compute @workgroup_size(256)
fn main(
    @builtin(global_invocation_id) gid: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    if (state[SLOT * 8u + DONE] != 0u) {
        return;
    }
    let i = gid.x;
    let dt = P.gravity.w;
    var err = 0.0;
    var count = 0.0;
    if (i < P.counts.x && is_dynamic(phase[i])) {
        var r = 0.0;
        if (phase[i] == 0u) {
            let xi = pos[i].xyz;
            let vi = vel[i].xyz;
            let ci = cell_coord(xi);
            for (var c = 0u; c < 27u; c = c + 1u) {
                let slots = cell_slots(ci, c);
                for (var k = slots.x; k < slots.y; k = k + 1u) {
                    let j = sorted[k];
                    var vj = vec3<f32>(0.0);
                    if (is_dynamic(phase[j])) {
                        vj = vel[j].xyz;
                    }
                    r = r + dot(vi - vj, vol_grad(xi - pos[j].xyz, j));
                }
            }
        }
        let rho = rho_p[i].x / P.fluid.y;
        // Read in every variant, so every variant's layout binds it.
        let k = kappa[i];
        if (SOLVE == 0u) {
            err = max(rho + dt * r - 1.0, 0.0);
            delta[i] = err * factor[i] / (dt * dt);
        } else if (SOLVE == 2u) {
            let e = rho + dt * r - 1.0;
            let omega = P.dfsph.y * exp2(-f32(state[SLOT * 8u + HALVINGS]));
            delta[i] = max(k + omega * e * factor[i] / (dt * dt), 0.0) - k;
            err = select(max(e, 0.0), abs(e), k > 0.0);
        } else {
            let e = select(0.0, max(r, 0.0), rho >= 0.999);
            delta[i] = e * factor[i] / dt;
            err = e * dt;
        }
        count = 1.0;
    } else if (i < P.counts.x) {
        delta[i] = 0.0;
    }
    let folded = fold_errors(lid, err, count);
    if (lid == 0u) {
        partials[wid.x] = folded;
    }
}
