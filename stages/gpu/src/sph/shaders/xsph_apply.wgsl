// Moves fluid particles by their XSPH correction times dt (velocities are left alone).
@group(0) @binding(1) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> shift: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= P.counts.x) {
        return;
    }
    pos[i] = vec4<f32>(pos[i].xyz + shift[i].xyz * P.gravity.w, pos[i].w);
}
