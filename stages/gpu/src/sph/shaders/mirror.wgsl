// Clamp faces as mirrors (`solver/mirror.rs` on the CPU), where P.flags.z is 1 (the clamp
// wall model under an explicit pressure solver): a fluid particle within h of a face sees
// the image of every fluid neighbour across it (across two faces at an edge, three at a
// corner), with the neighbour's mass, density and pressure and its velocity reflected.

// The faces within h of x: per axis the face's coordinate, and a bit per axis that has one.
struct Near {
    face: vec3<f32>,
    mask: u32,
}

fn near_faces(x: vec3<f32>) -> Near {
    var near = Near(vec3<f32>(0.0), 0u);
    if (P.flags.z == 0u) {
        return near;
    }
    let h = P.fluid.x;
    for (var a = 0u; a < 3u; a = a + 1u) {
        let open = a == 1u && P.domain_hi.w > 0.5;
        if (x[a] - P.domain_lo[a] < h) {
            near.face[a] = P.domain_lo[a];
            near.mask = near.mask | (1u << a);
        } else if (P.domain_hi[a] - x[a] < h && !open) {
            near.face[a] = P.domain_hi[a];
            near.mask = near.mask | (1u << a);
        }
    }
    return near;
}

// Whether `sub` (1..7, one bit per axis) names faces the particle is near.
fn is_image(near: Near, sub: u32) -> bool {
    return (sub & near.mask) == sub;
}

// x mirrored across the faces `sub` names.
fn image_of(x: vec3<f32>, near: Near, sub: u32) -> vec3<f32> {
    var y = x;
    for (var a = 0u; a < 3u; a = a + 1u) {
        if ((sub & (1u << a)) != 0u) {
            y[a] = 2.0 * near.face[a] - y[a];
        }
    }
    return y;
}

// v with the components normal to the faces `sub` names reversed.
fn image_velocity(v: vec3<f32>, sub: u32) -> vec3<f32> {
    var w = v;
    for (var a = 0u; a < 3u; a = a + 1u) {
        if ((sub & (1u << a)) != 0u) {
            w[a] = -w[a];
        }
    }
    return w;
}
