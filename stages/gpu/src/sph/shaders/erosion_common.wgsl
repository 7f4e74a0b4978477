// Shared by the erosion passes (`erosion/` on the CPU): the smoothing weight mass is shared
// out by, which receivers a giver sends to, and the workgroup fold of the step's erosion
// figures.
//
// Per particle, `state` holds (mass, sediment, ψ target, depth): mass for every phase (for
// moving particles it equals pos.w); sediment is a solid's erodible mass left, a fluid
// particle's carried sediment, a grain's time at rest on the bed; the ψ a static particle's
// pos.w relaxes toward; a solid's depth below its first surface.

// (1 − r²/h²)³: the poly6 shape without its normalization, for sharing mass by ratios.
fn share_w(r2: f32, h2: f32) -> f32 {
    let x = 1.0 - r2 / h2;
    if (x > 0.0) {
        return x * x * x;
    }
    return 0.0;
}

// Unit vector along gravity (zero without gravity).
fn down() -> vec3<f32> {
    let g = P.gravity.xyz;
    if (dot(g, g) > 0.0) {
        return normalize(g);
    }
    return vec3<f32>(0.0);
}

// How strongly giver of phase `gp` sends mass to receiver of phase `rp` at offset
// d = x_r − x_g (r2 = |d|²): solid → fluid (suspension) and fluid → solid (deposition) by
// the weight, fluid → fluid only downward (settling through the water).
fn share_weight(gp: u32, rp: u32, d: vec3<f32>, r2: f32, h2: f32) -> f32 {
    if ((gp == 1u && rp == 0u) || (gp == 0u && rp == 1u)) {
        return share_w(r2, h2);
    }
    if (gp == 0u && rp == 0u) {
        let below = dot(d, down());
        if (below > 0.0) {
            return share_w(r2, h2) * below / sqrt(r2);
        }
    }
    return 0.0;
}
