// Binning and counting sort of the resident particle state (gpu/sort.rs), once per
// right-hand-side evaluation, so that the pair kernel (pairs.wgsl) finds every cell's
// fluid and boundary particles as contiguous ranges, as in the host's view:
// 1. `bin`: each particle moves its cell-relative offsets into the cell it now lies in,
//    takes its key ((z·n_y + y)·2 + boundary)·n_x + x and a rank within the key from an
//    integer atomic counter;
// 2. `scan_block` / `add_block`: exclusive prefix sum of the counts into key starts,
//    256 keys per workgroup and level;
// 3. `scatter`: order[start(key) + rank] = particle;
// 4. `sort_cells`: each key's range sorted by particle identity, so the order, and with
//    it every floating-point sum of the pair kernel, does not depend on which atomic
//    increment came first (deterministic runs);
// 5. `permute4` / `permute1`: every state array gathered into the new order.

struct SortParams {
    n: u32,
    keys: u32,
    nx: u32,
    ny: u32,
    nz: u32,
    row_width: u32,
    cell: f32,
    // invocations per dispatch row over keys (sort_cells)
    key_row_width: u32,
    // the y cell side (the period over n_y where periodic)
    cell_y: f32,
    // 1: periodic in y, the cell index wraps
    periodic_y: u32,
}

// one level of the prefix sum
struct ScanParams {
    len: u32,
    blocks: u32,
    pad0: u32,
    pad1: u32,
}

@group(0) @binding(0) var<uniform> S: SortParams;

// bin
// (cell x, y, z, kind: 0 fluid, 1 wall)
@group(0) @binding(1) var<storage, read_write> bin_cell: array<vec4<i32>>;
// (offset from the cell's lower corner, cell x as f32)
@group(0) @binding(2) var<storage, read_write> bin_pos: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> bin_key: array<u32>;
@group(0) @binding(5) var<storage, read_write> bin_rank: array<u32>;
@group(0) @binding(6) var<storage, read_write> bin_count: array<atomic<u32>>;

fn index(gid: vec3<u32>) -> u32 {
    return gid.y * S.row_width + gid.x;
}

@compute @workgroup_size(64)
fn bin(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= S.n {
        return;
    }
    let c = bin_cell[i];
    var p = bin_pos[i];
    let side = vec3<f32>(S.cell, S.cell_y, S.cell);
    let moved = vec3<i32>(floor(p.xyz / side));
    let top = vec3<i32>(i32(S.nx) - 1, i32(S.ny) - 1, i32(S.nz) - 1);
    // a particle leaving the grid keeps its last cell (the domain check stops the run)
    var nc = clamp(c.xyz + moved, vec3<i32>(0), top);
    var dc = nc - c.xyz;
    if S.periodic_y == 1u {
        // across the period: the offset moves by the cells crossed, the index wraps
        let ny = i32(S.ny);
        nc.y = (((c.y + moved.y) % ny) + ny) % ny;
        dc.y = moved.y;
    }
    let shift = vec3<f32>(dc) * side;
    p = vec4<f32>(p.xyz - shift, f32(nc.x));
    bin_cell[i] = vec4<i32>(nc, c.w);
    bin_pos[i] = p;
    var boundary = 0u;
    if c.w != 0 {
        boundary = 1u;
    }
    let k = ((u32(nc.z) * S.ny + u32(nc.y)) * 2u + boundary) * S.nx + u32(nc.x);
    bin_key[i] = k;
    bin_rank[i] = atomicAdd(&bin_count[k], 1u);
}

// scan
@group(0) @binding(7) var<uniform> L: ScanParams;
@group(0) @binding(8) var<storage, read_write> scan_data: array<u32>;
@group(0) @binding(9) var<storage, read_write> scan_sums: array<u32>;

var<workgroup> partial: array<u32, 256>;

@compute @workgroup_size(256)
fn scan_block(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = wid.y * nwg.x + wid.x;
    let i = block * 256u + lid.x;
    var v = 0u;
    if i < L.len {
        v = scan_data[i];
    }
    partial[lid.x] = v;
    workgroupBarrier();
    for (var step = 1u; step < 256u; step *= 2u) {
        var add = 0u;
        if lid.x >= step {
            add = partial[lid.x - step];
        }
        workgroupBarrier();
        partial[lid.x] += add;
        workgroupBarrier();
    }
    if i < L.len {
        scan_data[i] = partial[lid.x] - v;
    }
    if lid.x == 255u && block < L.blocks {
        scan_sums[block] = partial[255];
    }
}

@compute @workgroup_size(256)
fn add_block(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = wid.y * nwg.x + wid.x;
    let i = block * 256u + lid.x;
    if i < L.len && block < L.blocks {
        scan_data[i] += scan_sums[block];
    }
}

// scatter
@group(0) @binding(10) var<storage, read_write> sc_start: array<u32>;
@group(0) @binding(11) var<storage, read_write> sc_key: array<u32>;
@group(0) @binding(12) var<storage, read_write> sc_rank: array<u32>;
@group(0) @binding(13) var<storage, read_write> sc_order: array<u32>;

@compute @workgroup_size(64)
fn scatter(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= S.n {
        return;
    }
    sc_order[sc_start[sc_key[i]] + sc_rank[i]] = i;
}

// sort_cells: one invocation per key, insertion sort by identity (a cell holds a few
// tens of particles)
@group(0) @binding(14) var<storage, read_write> cs_start: array<u32>;
@group(0) @binding(15) var<storage, read_write> cs_order: array<u32>;
@group(0) @binding(16) var<storage, read_write> cs_id: array<u32>;

@compute @workgroup_size(64)
fn sort_cells(@builtin(global_invocation_id) gid: vec3<u32>) {
    let k = gid.y * S.key_row_width + gid.x;
    if k >= S.keys {
        return;
    }
    let a = cs_start[k];
    let b = cs_start[k + 1u];
    for (var x = a + 1u; x < b; x++) {
        let v = cs_order[x];
        let idv = cs_id[v];
        var y = x;
        while y > a && cs_id[cs_order[y - 1u]] > idv {
            cs_order[y] = cs_order[y - 1u];
            y--;
        }
        cs_order[y] = v;
    }
}

// permute: dst[d] = src[order[d]]
@group(0) @binding(17) var<storage, read_write> pm_order: array<u32>;
@group(0) @binding(18) var<storage, read_write> pm_src4: array<vec4<u32>>;
@group(0) @binding(19) var<storage, read_write> pm_dst4: array<vec4<u32>>;
@group(0) @binding(20) var<storage, read_write> pm_src1: array<u32>;
@group(0) @binding(21) var<storage, read_write> pm_dst1: array<u32>;

@compute @workgroup_size(64)
fn permute4(@builtin(global_invocation_id) gid: vec3<u32>) {
    let d = index(gid);
    if d >= S.n {
        return;
    }
    pm_dst4[d] = pm_src4[pm_order[d]];
}

@compute @workgroup_size(64)
fn permute1(@builtin(global_invocation_id) gid: vec3<u32>) {
    let d = index(gid);
    if d >= S.n {
        return;
    }
    pm_dst1[d] = pm_src1[pm_order[d]];
}
