// Pass 3: exclusive prefix sum of the block totals, by one workgroup walking them in chunks.
@group(0) @binding(1) var<storage, read_write> block_sums: array<u32>;

var<workgroup> tmp: array<u32, 256>;
var<workgroup> carry: u32;

@compute @workgroup_size(256)
fn main(@builtin(local_invocation_id) lid: vec3<u32>) {
    let blocks = P.counts.y;
    if (lid.x == 0u) {
        carry = 0u;
    }
    workgroupBarrier();
    let chunks = (blocks + 255u) / 256u;
    for (var c = 0u; c < chunks; c = c + 1u) {
        let i = c * 256u + lid.x;
        var v = 0u;
        if (i < blocks) {
            v = block_sums[i];
        }
        tmp[lid.x] = v;
        workgroupBarrier();
        for (var off = 1u; off < 256u; off = off * 2u) {
            var add = 0u;
            if (lid.x >= off) {
                add = tmp[lid.x - off];
            }
            workgroupBarrier();
            tmp[lid.x] = tmp[lid.x] + add;
            workgroupBarrier();
        }
        let base = carry;
        workgroupBarrier();
        if (i < blocks) {
            block_sums[i] = base + tmp[lid.x] - v;
        }
        if (lid.x == 255u) {
            carry = base + tmp[255];
        }
        workgroupBarrier();
    }
}
