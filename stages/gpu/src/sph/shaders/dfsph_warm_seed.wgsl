// The warm start's increment (the constant-density solve's, SOLVE 0), after a rate pass
// has put each particle's plain Jacobi step at the start into δ: the Jacobi iterations only
// ever add stiffness, so a warm start that overshoots would stay in the step as energy the
// fluid never had. Only a particle the step compresses without pressure (δ > 0) starts warm,
// from half the kept stiffness (as the CPU solver does, uncapped); κ then starts from
// zero, and the kick that follows applies δ and adds it to κ (as the CPU solver does).
// IISPH's (SOLVE 2) is half the kept stiffness everywhere: its projected iterations take
// back what overshoots.
@group(0) @binding(1) var<storage, read_write> kappa: array<f32>;
@group(0) @binding(2) var<storage, read_write> delta: array<f32>;

const WARM: f32 = 0.5;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    let d = delta[i];
    if (SOLVE == 2u) {
        delta[i] = WARM * kappa[i];
    } else {
        delta[i] = select(0.0, WARM * kappa[i], d > 0.0);
    }
    kappa[i] = 0.0;
}
