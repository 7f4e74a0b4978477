// Erosion, pass 5: one workgroup folds the apply pass's partials (each thread a fixed
// stride, then a tree) into the step's erosion figures: mass eroded and deposited (f32
// bits), particles detached and settled. `psi_target.wgsl` reads them on the device.
@group(0) @binding(1) var<storage, read> partials: array<vec4<u32>>;
@group(0) @binding(2) var<storage, read_write> figures: array<vec4<u32>>;

@compute @workgroup_size(256)
fn main(@builtin(local_invocation_index) lid: u32) {
    let groups = (P.counts.x + 255u) / 256u;
    var eroded = 0.0;
    var deposited = 0.0;
    var detached = 0u;
    var settled = 0u;
    for (var k = lid; k < groups; k = k + 256u) {
        let p = partials[k];
        eroded = eroded + bitcast<f32>(p.x);
        deposited = deposited + bitcast<f32>(p.y);
        detached = detached + p.z;
        settled = settled + p.w;
    }
    let folded = fold_erosion(lid, eroded, deposited, detached, settled);
    if (lid == 0u) {
        figures[0] = folded;
    }
}
