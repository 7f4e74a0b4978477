// The step's figures, part 2: one workgroup folds the partials (each thread a fixed stride,
// then a tree), so the result is the same on every run: xy the largest squared speed and the
// summed density error (f32 bits), z the fluid count, w the first particle to stop at.
@group(0) @binding(1) var<storage, read> partials: array<vec4<u32>>;
@group(0) @binding(2) var<storage, read_write> figures: array<vec4<u32>>;

@compute @workgroup_size(256)
fn main(@builtin(local_invocation_index) lid: u32) {
    let groups = (P.counts.x + 255u) / 256u;
    var v2 = 0.0;
    var err = 0.0;
    var fluid = 0u;
    var bad = 0xffffffffu;
    for (var k = lid; k < groups; k = k + 256u) {
        let p = partials[k];
        v2 = max(v2, bitcast<f32>(p.x));
        err = err + bitcast<f32>(p.y);
        fluid = fluid + p.z;
        bad = min(bad, p.w);
    }
    let folded = fold(lid, v2, err, fluid, bad);
    if (lid == 0u) {
        figures[0] = folded;
    }
}
