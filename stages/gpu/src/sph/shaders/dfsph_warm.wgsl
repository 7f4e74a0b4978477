// The start of a DFSPH solve (SOLVE 0: constant density, 1: divergence). With warm start on
// (P.flags.y != 0) the constant-density solve's stiffness kept from the last step (κ itself:
// a tank at rest needs the same κ at any dt) stays in κ for `dfsph_warm_seed`, which turns it into the first
// increment once the rate pass has measured the error at the start; otherwise, and always
// for the divergence solve, κ starts at zero. δ starts at zero.
// It also arms the solve's indirect dispatches (rate and kick: every particle's workgroups), which `dfsph_check` switches off once it converges.
@group(0) @binding(1) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(2) var<storage, read_write> delta: array<f32>;
@group(0) @binding(3) var<storage, read_write> args: array<u32>;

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
    delta[i] = 0.0;
    if (P.flags.y == 0u || SOLVE == 1u) {
        kappa[i] = 0.0;
    }
}
