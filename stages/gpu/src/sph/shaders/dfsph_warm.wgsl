// The start of a DFSPH solve (SOLVE 0: constant density, 1: divergence): the stiffness kept
// from the last step (as dt²κ or dt·κ, independent of dt) becomes this step's first increment
// δ = ½κ/dt² (or /dt) and κ starts from zero, so the kick that follows applies the warm
// start and adds it back to κ; with warm start off (P.flags.y == 0) δ and κ start at zero.
// It also arms the solve's indirect dispatches (rate and kick: every particle's workgroups), which `dfsph_check` switches off once it converges.
@group(0) @binding(1) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(2) var<storage, read_write> delta: array<f32>;
@group(0) @binding(3) var<storage, read_write> args: array<u32>;

const WARM: f32 = 0.5;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i == 0u) {
        let groups = (P.counts.x + 255u) / 256u;
        for (var k = 0u; k < 9u; k = k + 1u) {
            args[k] = 1u;
        }
        args[0] = groups;
        args[6] = groups;
    }
    if (i >= P.counts.x) {
        return;
    }
    let dt = P.gravity.w;
    let scale = select(1.0 / dt, 1.0 / (dt * dt), SOLVE == 0u);
    delta[i] = select(0.0, WARM * kappa[i] * scale, P.flags.y != 0u);
    kappa[i] = 0.0;
}
