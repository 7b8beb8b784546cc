// The modified dynamic boundary condition on the resident state (cpu/mdbc.rs is the
// host's version and the reference): each boundary particle with a ghost node takes the
// density of the fluid at that node, interpolated to first order (Liu & Liu 2006) and
// extrapolated back to the particle, ρ_k = ρ_g + (x_k − x_g)·∇ρ_g (English et al. 2022).
// With d_j = x_j − x_g in units of h and F_j d_j = ∇_g W in units of 1/h, solve
//   [Σ V W,   Σ V W d ] [ρ_g − ρ₀]   [Σ V (ρ − ρ₀) W]
//   [Σ V F d, Σ V F d⊗d] [∇ρ_g    ] = [Σ V (ρ − ρ₀) F d],
// the host's system with ρ₀ taken out of both sides (m = V ρ), so that f32 carries the
// density increments the resident state stores. Where the system is ill-conditioned the
// Shepard value is taken without gradient, with little fluid (Σ V W < 0.05) ρ₀. Runs
// after the sort and before the properties, writing ρ − ρ₀ of those particles only.

struct MdbcParams {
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
    // 1: densities below ρ₀ are raised to it (scheme.boundary_density_floor)
    floor: u32,
    cell: f32,
    cell_y: f32,
    inv_h: f32,
    // the kernel's normalisation α of W = α (1 − q/2)⁴ (2q + 1)
    alpha: f32,
    rho0: f32,
    // 1: a native 2-D run, whose system is singular in y (cpu/mdbc.rs, planar_system)
    planar: u32,
}

@group(0) @binding(0) var<uniform> M: MdbcParams;
// (ox, oy, oz, cell x as f32)
@group(0) @binding(1) var<storage, read> posc: array<vec4<f32>>;
// (vx, vy, vz, ρ − ρ₀): the boundary particles' w is written
@group(0) @binding(2) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> mass: array<f32>;
// (cell x, cell y, cell z, kind: 0 fluid, 1 wall, 2 body)
@group(0) @binding(4) var<storage, read> cells: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read> key_start: array<u32>;
@group(0) @binding(6) var<storage, read> id: array<u32>;
// by identity: (ghost-node offset from the particle, 1 if it has one)
@group(0) @binding(7) var<storage, read> ghost: array<vec4<f32>>;

fn key(x: u32, y: u32, z: u32, boundary: u32) -> u32 {
    return ((z * M.ny + y) * 2u + boundary) * M.nx + x;
}

struct Moments {
    // Σ V W, Σ V W d, Σ V F d
    vw: f32,
    vwd: vec3<f32>,
    vfd: vec3<f32>,
    // Σ V F d⊗d: (xx, xy, xz), (yy, yz, zz)
    vfdd0: vec3<f32>,
    vfdd1: vec3<f32>,
    // Σ V (ρ − ρ₀) W, Σ V (ρ − ρ₀) F d
    rw: f32,
    rfd: vec3<f32>,
}

// the fluid sources first … last of one stencil row, the ghost `g` as a pair target:
// (offset in its cell, its cell x as f32); by, bz its y, z offsets from the row's cells
fn row(s: ptr<function, Moments>, first: u32, last: u32, g: vec4<f32>, by: f32, bz: f32, flip: vec2<f32>) {
    for (var j = first; j < last; j++) {
        let o = posc[j];
        // d = x_j − g in units of h
        let d = -vec3<f32>(
            (g.x - flip.x * o.x) + (g.w - flip.x * o.w) * M.cell,
            by - flip.y * o.y,
            bz - o.z,
        ) * M.inv_h;
        let q2 = dot(d, d);
        if q2 >= 4.0 {
            continue;
        }
        let q = sqrt(q2);
        let t = 1.0 - 0.5 * q;
        let t3 = t * t * t;
        let w = M.alpha * t3 * t * (2.0 * q + 1.0);
        let f = 5.0 * M.alpha * t3;
        let e = vel[j].w;
        let vol = mass[j] / (M.rho0 + e);
        let a = vol * w;
        let b = vol * f;
        (*s).vw += a;
        (*s).vwd += a * d;
        (*s).vfd += b * d;
        (*s).vfdd0 += b * d.x * d;
        (*s).vfdd1 += b * vec3<f32>(d.y * d.y, d.y * d.z, d.z * d.z);
        (*s).rw += e * a;
        (*s).rfd += e * b * d;
    }
}

// Gaussian elimination with partial pivoting; ok = false where a pivot is below 1e-3 of
// its column's largest entry (the host's solve4)
var<private> ok: bool;

fn solve4(a_in: mat4x4<f32>, b_in: vec4<f32>) -> vec4<f32> {
    // rows of the system as vectors (a[r][c] = rows[r][c])
    var rows = array<vec4<f32>, 4>(a_in[0], a_in[1], a_in[2], a_in[3]);
    var rhs = array<f32, 4>(b_in.x, b_in.y, b_in.z, b_in.w);
    ok = true;
    for (var c = 0; c < 4; c++) {
        var p = c;
        var scale = 0.0;
        for (var r = c; r < 4; r++) {
            let v = abs(rows[r][c]);
            scale = max(scale, v);
            if v > abs(rows[p][c]) {
                p = r;
            }
        }
        if abs(rows[p][c]) <= 1e-3 * max(scale, 1.17549435e-38) || rows[p][c] == 0.0 {
            ok = false;
            return vec4<f32>(0.0);
        }
        let tr = rows[c];
        rows[c] = rows[p];
        rows[p] = tr;
        let tb = rhs[c];
        rhs[c] = rhs[p];
        rhs[p] = tb;
        for (var r = c + 1; r < 4; r++) {
            let f = rows[r][c] / rows[c][c];
            rows[r] -= f * rows[c];
            rhs[r] -= f * rhs[c];
        }
    }
    var x = array<f32, 4>(0.0, 0.0, 0.0, 0.0);
    for (var c = 3; c >= 0; c--) {
        var s = 0.0;
        for (var k = c + 1; k < 4; k++) {
            s += rows[c][k] * x[k];
        }
        x[c] = (rhs[c] - s) / rows[c][c];
    }
    return vec4<f32>(x[0], x[1], x[2], x[3]);
}

@compute @workgroup_size(64)
fn ghost_densities(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.y * M.row_width + gid.x;
    if i >= M.n {
        return;
    }
    let m = cells[i];
    if m.w == 0u {
        return;
    }
    let gh = ghost[id[i]];
    if gh.w == 0.0 {
        return;
    }
    // the ghost node's cell and its offset there; a node beyond the grid is referred to
    // the nearest cell inside (its distances stay exact, its stencil covers its support)
    let sides = vec3<f32>(M.cell, M.cell_y, M.cell);
    let o = posc[i].xyz + gh.xyz;
    let shift = vec3<i32>(floor(o / sides));
    var c = vec3<i32>(m.xyz) + shift;
    let dims = vec3<i32>(i32(M.nx), i32(M.ny), i32(M.nz));
    if M.periodic_y == 1u {
        c.y = ((c.y % dims.y) + dims.y) % dims.y;
    }
    let cc = clamp(c, vec3<i32>(0), dims - 1);
    let moved = cc - vec3<i32>(m.xyz);
    var go = o - vec3<f32>(moved) * sides;
    if M.periodic_y == 1u {
        // the wrap moved the cell, not the node: the offset follows the unwrapped cell
        go.y = o.y - f32(shift.y) * M.cell_y;
    }
    let g = vec4<f32>(go, f32(cc.x));
    var s = Moments(0.0, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), 0.0, vec3<f32>(0.0));
    let r = M.radius;
    for (var dz = -r; dz <= r; dz++) {
        let z = cc.z + dz;
        if z < 0 || z >= dims.z {
            continue;
        }
        let bz = g.z - f32(dz) * M.cell;
        for (var dy = -M.radius_y; dy <= M.radius_y; dy++) {
            var y = cc.y + dy;
            var by = g.y - f32(dy) * M.cell_y;
            var fy = 1.0;
            if M.periodic_y == 1u {
                y = ((y % dims.y) + dims.y) % dims.y;
            } else if y < 0 && (M.mirror & 2u) != 0u {
                // cell −1 − y seen across the plane y = 0
                y = -1 - y;
                by = g.y - f32(dy + 1) * M.cell_y;
                fy = -1.0;
            }
            if y < 0 || y >= dims.y {
                continue;
            }
            let yu = u32(y);
            let zu = u32(z);
            let x0 = u32(max(cc.x - r, 0));
            let x1 = u32(min(cc.x + r, dims.x - 1));
            row(&s, key_start[key(x0, yu, zu, 0u)], key_start[key(x1, yu, zu, 0u) + 1u], g, by, bz, vec2<f32>(1.0, fy));
            // cells 0 … r − x − 1 seen across the plane x = 0
            let xm = r - cc.x - 1;
            if (M.mirror & 1u) != 0u && xm >= 0 {
                let xe = u32(min(xm, dims.x - 1));
                row(&s, key_start[key(0u, yu, zu, 0u)], key_start[key(xe, yu, zu, 0u) + 1u], g, by, bz, vec2<f32>(-1.0, fy));
            }
        }
    }
    var e = 0.0;
    if s.vw >= 0.05 {
        // the columns of mat4x4 are given here as the system's rows (solve4 reads them so)
        var a = mat4x4<f32>(
            vec4<f32>(s.vw, s.vwd),
            vec4<f32>(s.vfd.x, s.vfdd0.x, s.vfdd0.y, s.vfdd0.z),
            vec4<f32>(s.vfd.y, s.vfdd0.y, s.vfdd1.x, s.vfdd1.y),
            vec4<f32>(s.vfd.z, s.vfdd0.z, s.vfdd1.y, s.vfdd1.z),
        );
        if M.planar == 1u {
            // the y row and column vanish in the plane: a unit diagonal decouples ∂ρ/∂y
            a[0].z = 0.0;
            a[1].z = 0.0;
            a[3].z = 0.0;
            a[2] = vec4<f32>(0.0, 0.0, 1.0, 0.0);
        }
        let x = solve4(a, vec4<f32>(s.rw, s.rfd));
        if ok {
            // ∇ρ per unit d/h: (x_k − g)·∇ρ = −(offset/h)·∇ρ
            e = x.x - dot(gh.xyz, x.yzw) * M.inv_h;
        } else {
            e = s.rw / s.vw;
        }
    }
    if M.floor == 1u && e < 0.0 {
        e = 0.0;
    }
    vel[i].w = e;
}
