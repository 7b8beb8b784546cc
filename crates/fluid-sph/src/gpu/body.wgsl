// The body on the resident GPU state (gpu/body.rs), as body.rs and Simulation do on the
// host: body particle k sits at X_k + Σ_r q_r d_r(X_k) and moves with Σ_r q̇_r d_r(X_k)
// (`place`), and the fluid's force on it, f_k = m_k a_k from the pair terms (eq. 16),
// is projected on every field, F_s = Σ_k f_k · w_s(X_k), and summed into the total
// force (`gather_forces`, `project`: one workgroup per output, a fixed summation tree,
// so the result does not depend on scheduling). Only these sums go back to the host.

struct BodyParams {
    n: u32,
    // body particles
    nb: u32,
    coordinates: u32,
    projections: u32,
    row_width: u32,
    cell: f32,
    cell_y: f32,
    pad: u32,
}

// q_r and q̇_r, four to a vector
struct Kin {
    q: array<vec4<f32>, 4>,
    qdot: array<vec4<f32>, 4>,
}

// `Clock` and `NONE`: clock.wgsl, prepended (body.rs).

@group(0) @binding(0) var<uniform> B: BodyParams;
@group(0) @binding(1) var<uniform> kin: Kin;
@group(0) @binding(2) var<storage, read_write> cell: array<vec4<i32>>;
@group(0) @binding(3) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> ids: array<u32>;
// body-local index of each particle identity, NONE if not a body particle
@group(0) @binding(6) var<storage, read_write> body_of: array<u32>;
// per body particle: (offset of X_k from its cell's corner, 0), (that cell as f32, 0)
@group(0) @binding(7) var<storage, read_write> reference: array<vec4<f32>>;
// d_r(X_k) at [r·nb + k]
@group(0) @binding(8) var<storage, read_write> motion: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> clock: Clock;

fn index(gid: vec3<u32>) -> u32 {
    return gid.y * B.row_width + gid.x;
}

fn coordinate(a: array<vec4<f32>, 4>, r: u32) -> f32 {
    return a[r / 4u][r % 4u];
}

@compute @workgroup_size(64)
fn place(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= B.n || clock.frozen != 0u {
        return;
    }
    let k = body_of[ids[i]];
    if k == NONE {
        return;
    }
    var d = vec3<f32>(0.0);
    var v = vec3<f32>(0.0);
    for (var r = 0u; r < B.coordinates; r++) {
        let f = motion[r * B.nb + k].xyz;
        d += coordinate(kin.q, r) * f;
        v += coordinate(kin.qdot, r) * f;
    }
    let c = cell[i];
    let home = reference[2u * k + 1u].xyz;
    let side = vec3<f32>(B.cell, B.cell_y, B.cell);
    // the cell difference is a small whole number: exact in f32
    let off = reference[2u * k].xyz + (home - vec3<f32>(c.xyz)) * side + d;
    pos[i] = vec4<f32>(off, pos[i].w);
    vel[i] = vec4<f32>(v, vel[i].w);
}

@group(0) @binding(10) var<storage, read_write> acc: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read_write> mass: array<f32>;
// m_k a_k per body particle
@group(0) @binding(12) var<storage, read_write> force: array<vec4<f32>>;

@compute @workgroup_size(64)
fn gather_forces(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= B.n {
        return;
    }
    let k = body_of[ids[i]];
    if k == NONE {
        return;
    }
    force[k] = vec4<f32>(mass[i] * acc[i].xyz, 0.0);
}

// w_s(X_k) at [s·nb + k]
@group(0) @binding(13) var<storage, read_write> projection: array<vec4<f32>>;
// F_0 … F_{S−1}, then the total force (x, y, z)
@group(0) @binding(14) var<storage, read_write> generalised: array<f32>;

var<workgroup> partial: array<f32, 256>;

@compute @workgroup_size(256)
fn project(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
    let s = wid.x;
    var sum = 0.0;
    for (var k = lid.x; k < B.nb; k += 256u) {
        let f = force[k].xyz;
        if s < B.projections {
            sum += dot(f, projection[s * B.nb + k].xyz);
        } else {
            sum += f[s - B.projections];
        }
    }
    partial[lid.x] = sum;
    workgroupBarrier();
    for (var h = 128u; h > 0u; h >>= 1u) {
        if lid.x < h {
            partial[lid.x] += partial[lid.x + h];
        }
        workgroupBarrier();
    }
    if lid.x == 0u {
        generalised[s] = partial[0];
    }
}
