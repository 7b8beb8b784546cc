// Particle shifting on the resident state (cpu/shifting.rs is the host's version and the
// reference): δr_i = −A h |v_i| dt ∇C_i, not for free-surface particles and only along
// the surface for those near it, optionally with Lind et al.'s Taylor correction of the
// shifted particle's density and velocity. From the configuration of the corrector's
// evaluation, in three passes:
// - `concentration` (after the corrector's pair terms): ∇C_i = Σ_j V_j ∇_iW_ij and
//   ∇·r_i = −Σ_j V_j r_ij·∇_iW_ij over the fluid and boundary neighbours of every fluid
//   particle;
// - `shift_direction` (before the corrector overwrites the half-step fields): for a
//   fluid particle not on the surface (∇·r ≥ threshold), d_i = −A h ∇C_i, without its
//   component along the outward normal −∇(∇·r)_i when a fluid neighbour is a surface
//   particle (the host marks the band from the surface particles; the relation is
//   symmetric, so here each particle looks for one), and with the correction the
//   derivatives along d_i of the half-step density and velocity, d·∇ρ and (d·∇)v, from
//   ∇φ_i = Σ_j V_j (φ_j − φ_i) ∇_iW_ij over fluid neighbours;
// - `apply_shift` (after the corrector): δr_i = s d_i with s = |v_i^{n+1}| dt, shortened
//   so that |δr| is at most the limit; ρ_i += s d·∇ρ, v_i += s (d·∇)v (both linear in δr).
// The stencil is the pair kernel's: y cells wrapped over a periodic slab, the cells
// across a symmetry plane read as mirror images.

struct ShiftParams {
    n: u32,
    row_width: u32,
    nx: u32,
    ny: u32,
    nz: u32,
    radius: i32,
    radius_y: i32,
    periodic_y: u32,
    // bit 0: a symmetry plane at the grid's x = 0, bit 1 at y = 0
    mirror: u32,
    // 1: the Taylor correction of density and velocity
    correction: u32,
    cell: f32,
    cell_y: f32,
    inv_h: f32,
    // W'(r)/r = gc (1 − q/2)³
    gc: f32,
    support2: f32,
    // ∇·r below which a particle is free surface
    threshold: f32,
    // A h
    coefficient_h: f32,
    // the largest shift (m)
    limit: f32,
    pad0: u32,
    pad1: u32,
}

// `Clock`: clock.wgsl, prepended (shifting.rs).

@group(0) @binding(0) var<uniform> S: ShiftParams;
// (ox, oy, oz, cell x as f32)
@group(0) @binding(1) var<storage, read> posc: array<vec4<f32>>;
// (vx, vy, vz, ρ − ρ₀) at the half step
@group(0) @binding(2) var<storage, read> velr: array<vec4<f32>>;
// (P/ρ², c, m, V)
@group(0) @binding(3) var<storage, read> props: array<vec4<f32>>;
// (cell x, cell y, cell z, kind: 0 fluid, 1 wall, 2 body)
@group(0) @binding(4) var<storage, read> cells: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read> key_start: array<u32>;
// (∇C, ∇·r) of fluid particles; ∇·r is huge for boundary ones
@group(0) @binding(6) var<storage, read_write> measures: array<vec4<f32>>;
// (d, unused)
@group(0) @binding(7) var<storage, read_write> direction: array<vec4<f32>>;
// (d·∇ρ, (d·∇)v)
@group(0) @binding(8) var<storage, read_write> along: array<vec4<f32>>;
// the state `apply_shift` moves: (offset, cell x as f32) and (velocity, ρ − ρ₀)
@group(0) @binding(9) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(10) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> clock: Clock;

fn key(x: u32, y: u32, z: u32, boundary: u32) -> u32 {
    return ((z * S.ny + y) * 2u + boundary) * S.nx + x;
}

// What the rows sum, per invocation: 0 the concentration pass, 1 the direction pass.
var<private> mode: u32;
// the target: offset in its cell and cell x, half-step velocity and density, ∇·r
var<private> t_o: vec4<f32>;
var<private> t_v: vec4<f32>;
var<private> t_div: f32;
// concentration pass: ∇C, ∇·r
var<private> grad_c: vec3<f32>;
var<private> div: f32;
// direction pass: a surface particle among the fluid neighbours, ∇(∇·r), ∇ρ and the
// gradients of the velocity's components (column a: ∇v_a)
var<private> near: bool;
var<private> grad_div: vec3<f32>;
var<private> grad_rho: vec3<f32>;
var<private> grad_v: mat3x3<f32>;

// the sources first … last of one stencil row; by, bz the target's y, z offsets from
// the row's cells, `flip` the mirror image's sign of x and y
fn row(first: u32, last: u32, by: f32, bz: f32, flip: vec2<f32>) {
    for (var j = first; j < last; j++) {
        let o = posc[j];
        let r = vec3<f32>(
            (t_o.x - flip.x * o.x) + (t_o.w - flip.x * o.w) * S.cell,
            by - flip.y * o.y,
            bz - o.z,
        );
        let r2 = dot(r, r);
        if r2 >= S.support2 || r2 == 0.0 {
            continue;
        }
        let t = max(1.0 - 0.5 * sqrt(r2) * S.inv_h, 0.0);
        let f = S.gc * t * t * t * props[j].w;
        if mode == 0u {
            grad_c += f * r;
            div -= f * r2;
        } else {
            let dj = measures[j].w;
            near = near || dj < S.threshold;
            grad_div += (f * (dj - t_div)) * r;
            // the Taylor correction's gradients, only where it is asked for
            if S.correction == 1u {
                let v = velr[j];
                grad_rho += (f * (v.w - t_v.w)) * r;
                let dv = vec3<f32>(flip.x * v.x, flip.y * v.y, v.z) - t_v.xyz;
                grad_v += mat3x3<f32>((f * dv.x) * r, (f * dv.y) * r, (f * dv.z) * r);
            }
        }
    }
}

// every stencil row of target `m` (its cell and kind): fluid rows, and boundary rows
// with `boundary`
fn walk(m: vec4<u32>, boundary: bool) {
    let r = S.radius;
    for (var dz = -r; dz <= r; dz++) {
        let z = i32(m.z) + dz;
        if z < 0 || z >= i32(S.nz) {
            continue;
        }
        let bz = t_o.z - f32(dz) * S.cell;
        for (var dy = -S.radius_y; dy <= S.radius_y; dy++) {
            var y = i32(m.y) + dy;
            var by = t_o.y - f32(dy) * S.cell_y;
            var fy = 1.0;
            if S.periodic_y == 1u {
                y = ((y % i32(S.ny)) + i32(S.ny)) % i32(S.ny);
            } else if y < 0 && (S.mirror & 2u) != 0u {
                // cell −1 − y seen across the plane y = 0
                y = -1 - y;
                by = t_o.y - f32(dy + 1) * S.cell_y;
                fy = -1.0;
            }
            if y < 0 || y >= i32(S.ny) {
                continue;
            }
            let yu = u32(y);
            let zu = u32(z);
            let x0 = u32(max(i32(m.x) - r, 0));
            let x1 = u32(min(i32(m.x) + r, i32(S.nx) - 1));
            let flip = vec2<f32>(1.0, fy);
            row(key_start[key(x0, yu, zu, 0u)], key_start[key(x1, yu, zu, 0u) + 1u], by, bz, flip);
            if boundary {
                row(key_start[key(x0, yu, zu, 1u)], key_start[key(x1, yu, zu, 1u) + 1u], by, bz, flip);
            }
            // cells 0 … r − x − 1 seen across the plane x = 0
            let xm = r - i32(m.x) - 1;
            if (S.mirror & 1u) != 0u && xm >= 0 {
                let xe = u32(min(xm, i32(S.nx) - 1));
                let mflip = vec2<f32>(-1.0, fy);
                row(key_start[key(0u, yu, zu, 0u)], key_start[key(xe, yu, zu, 0u) + 1u], by, bz, mflip);
                if boundary {
                    row(key_start[key(0u, yu, zu, 1u)], key_start[key(xe, yu, zu, 1u) + 1u], by, bz, mflip);
                }
            }
        }
    }
}

fn index(gid: vec3<u32>) -> u32 {
    return gid.y * S.row_width + gid.x;
}

@compute @workgroup_size(64)
fn concentration(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= S.n {
        return;
    }
    let m = cells[i];
    if m.w != 0u {
        measures[i] = vec4<f32>(0.0, 0.0, 0.0, 3.0e38);
        return;
    }
    mode = 0u;
    t_o = posc[i];
    grad_c = vec3<f32>(0.0);
    div = 0.0;
    walk(m, true);
    measures[i] = vec4<f32>(grad_c, div);
}

@compute @workgroup_size(64)
fn shift_direction(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= S.n {
        return;
    }
    let m = cells[i];
    let me = measures[i];
    if m.w != 0u || me.w < S.threshold {
        direction[i] = vec4<f32>(0.0);
        along[i] = vec4<f32>(0.0);
        return;
    }
    mode = 1u;
    t_o = posc[i];
    t_v = velr[i];
    t_div = me.w;
    near = false;
    grad_div = vec3<f32>(0.0);
    grad_rho = vec3<f32>(0.0);
    grad_v = mat3x3<f32>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    walk(m, false);
    var d = -S.coefficient_h * me.xyz;
    if near {
        let g2 = dot(grad_div, grad_div);
        if g2 > 0.0 {
            d -= (dot(d, grad_div) / g2) * grad_div;
        }
    }
    direction[i] = vec4<f32>(d, 0.0);
    if S.correction == 1u {
        along[i] = vec4<f32>(dot(d, grad_rho), dot(d, grad_v[0]), dot(d, grad_v[1]), dot(d, grad_v[2]));
    } else {
        along[i] = vec4<f32>(0.0);
    }
}

@compute @workgroup_size(64)
fn apply_shift(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= S.n || clock.frozen != 0u {
        return;
    }
    let d = direction[i].xyz;
    let dd = dot(d, d);
    if dd == 0.0 {
        return;
    }
    let v = vel[i];
    var s = length(v.xyz) * clock.dt;
    let len = sqrt(dd);
    if s * len > S.limit {
        s = S.limit / len;
    }
    let p = pos[i];
    pos[i] = vec4<f32>(p.xyz + s * d, p.w);
    let c = along[i];
    vel[i] = vec4<f32>(v.xyz + s * c.yzw, v.w + s * c.x);
}
