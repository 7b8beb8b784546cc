// The pair terms of the WCSPH right-hand side, one invocation per target entry of the
// sorted view: the same gather loop as the CPU backend (cpu/pairs.rs) — continuity,
// density diffusion (Molteni, Fourtakas or Antuono, fluid neighbours of fluid targets,
// and boundary ones with diffuse_with_boundary), momentum with Monaghan's artificial
// viscosity and the optional laminar viscosity, and ν of eq. (13). Positions are f32
// offsets from the lower corner of each particle's cell, so large domains keep their
// accuracy. No atomics: every target sums its own neighbours (deterministic). The
// host's view carries periodic and mirror images as ghosts; the resident state has
// none, and the loop wraps the y cells of a periodic slab and reads the cells across a
// symmetry plane as mirror images (offset and normal velocity reversed: `flip`).

struct Params {
    h: f32,
    inv_h: f32,
    gc: f32,
    eta2: f32,
    alpha: f32,
    // 4ν₀ of the laminar viscosity, 0 without
    laminar4: f32,
    diffusion: f32,
    hydrostatic: f32,
    cell: f32,
    support2: f32,
    radius: i32,
    nx: u32,
    ny: u32,
    nz: u32,
    entries: u32,
    n_real: u32,
    row_width: u32,
    // 1: Antuono's diffusion with the renormalised density gradients in `grad`;
    // 2: `grad[0].x` is the ratio of gravity now to its full value (resident state,
    // gravity ramped in), which scales the Fourtakas term
    gradient: u32,
    // added to the stored densities: 0 where `velr.w` is ρ (the host's view), ρ₀ where
    // it is ρ − ρ₀ (the resident state of gpu/resident.rs, which keeps density
    // increments to f32 precision of the offset, not of ρ)
    rho_base: f32,
    // the y stencil and cell side (the x, z ones where there is no periodicity in y)
    radius_y: i32,
    cell_y: f32,
    // 1: periodic in y over the grid's n_y cells (the resident state; the host's view
    // has ghost images instead)
    periodic_y: u32,
    // bit 0: a symmetry plane at the grid's x = 0, bit 1 at y = 0 (resident state)
    mirror: u32,
    // factor on α and 4ν₀ in fluid–boundary pairs (fluid.boundary_viscosity)
    boundary_viscosity: f32,
    // 1: density diffusion over the boundary neighbours of fluid targets as well
    diffuse_with_boundary: u32,
}

@group(0) @binding(0) var<uniform> P: Params;
// (ox, oy, oz, cell x as f32)
@group(0) @binding(1) var<storage, read> posc: array<vec4<f32>>;
// (vx, vy, vz, ρ − rho_base)
@group(0) @binding(2) var<storage, read> velr: array<vec4<f32>>;
// (P/ρ², c, mass, volume)
@group(0) @binding(3) var<storage, read> props: array<vec4<f32>>;
// (cell x, cell y, cell z, kind: 0 fluid, 1 wall, 2 body; + 4 if a ghost)
@group(0) @binding(4) var<storage, read> cells: array<vec4<u32>>;
@group(0) @binding(5) var<storage, read> key_start: array<u32>;
// (ax, ay, az, dρ/dt)
@group(0) @binding(6) var<storage, read_write> out_acc: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> out_nu: array<f32>;
// (∂ρ/∂x, ∂ρ/∂y, ∂ρ/∂z, unused) when P.gradient == 1; [0].x the gravity ratio when 2
@group(0) @binding(8) var<storage, read> grad: array<vec4<f32>>;

// ρ₀ g / c₀² of this evaluation (P.hydrostatic, scaled by the gravity ratio in the
// resident state)
var<private> hydrostatic: f32;

fn key(x: u32, y: u32, z: u32, boundary: u32) -> u32 {
    return ((z * P.ny + y) * 2u + boundary) * P.nx + x;
}

struct Sums {
    cont: f32,
    ax: f32,
    ay: f32,
    az: f32,
    diff: f32,
    nu: f32,
}

fn row(
    s: ptr<function, Sums>,
    first: u32,
    last: u32,
    t_o: vec4<f32>,
    t_v: vec4<f32>,
    t_p: vec4<f32>,
    by: f32,
    bz: f32,
    mom: bool,
    diff: bool,
    t_g: vec3<f32>,
    flip: vec2<f32>,
    visc: f32,
) {
    for (var j = first; j < last; j++) {
        let o = posc[j];
        let rx = (t_o.x - flip.x * o.x) + (t_o.w - flip.x * o.w) * P.cell;
        let ry = by - flip.y * o.y;
        let rz = bz - o.z;
        let r2 = rx * rx + ry * ry + rz * rz;
        if r2 >= P.support2 {
            continue;
        }
        let v = velr[j];
        let pr = props[j];
        let q = sqrt(r2) * P.inv_h;
        let w = max(1.0 - 0.5 * q, 0.0);
        let fac = P.gc * w * w * w;
        let dvx = t_v.x - flip.x * v.x;
        let dvy = t_v.y - flip.y * v.y;
        let dvz = t_v.z - v.z;
        let vdr = dvx * rx + dvy * ry + dvz * rz;
        let inv = 1.0 / (r2 + P.eta2);
        (*s).cont += pr.w * fac * vdr;
        if mom {
            let mu = P.h * min(vdr, 0.0) * inv;
            let pi = -visc * P.alpha * (t_p.y + pr.y) * mu / (t_v.w + v.w + 2.0 * P.rho_base);
            let coef = pr.z * (t_p.x + pr.x + pi) * fac;
            (*s).ax -= coef * rx;
            (*s).ay -= coef * ry;
            (*s).az -= coef * rz;
            let lam = pr.z * visc * P.laminar4 * r2 * fac * inv / (t_v.w + v.w + 2.0 * P.rho_base);
            (*s).ax += lam * dvx;
            (*s).ay += lam * dvy;
            (*s).az += lam * dvz;
            var nu = abs(P.h * vdr * inv);
            if w <= 0.0 {
                nu = 0.0;
            }
            (*s).nu = max((*s).nu, nu);
        }
        if diff {
            var psi = v.w - t_v.w - hydrostatic * rz;
            if P.gradient == 1u {
                let g = t_g + grad[j].xyz;
                psi += 0.5 * (g.x * rx + g.y * ry + g.z * rz);
            }
            (*s).diff += psi * (-fac) * r2 * inv * pr.w;
        }
    }
}

@compute @workgroup_size(64)
fn pair_terms(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.y * P.row_width + gid.x;
    if i >= P.entries {
        return;
    }
    let m = cells[i];
    if m.w >= 4u {
        // a ghost: its sums are not used
        out_acc[i] = vec4<f32>(0.0);
        out_nu[i] = 0.0;
        return;
    }
    let kind = m.w;
    let t_o = posc[i];
    let t_v = velr[i];
    let t_p = props[i];
    var t_g = vec3<f32>(0.0);
    hydrostatic = P.hydrostatic;
    if P.gradient == 1u {
        t_g = grad[i].xyz;
    } else if P.gradient == 2u {
        hydrostatic *= grad[0].x;
    }
    var s = Sums(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let r = P.radius;
    let with_diff = P.diffusion != 0.0 && kind == 0u;
    // diffusion over a fluid target's boundary rows
    let bound_diff = with_diff && P.diffuse_with_boundary == 1u;
    // viscous factors of the boundary rows and of the fluid rows (1 for a fluid target,
    // the fluid–boundary factor for a body target; walls sum no momentum)
    let bvisc = P.boundary_viscosity;
    var fvisc = 1.0;
    if kind != 0u {
        fvisc = bvisc;
    }
    for (var dz = -r; dz <= r; dz++) {
        let z = i32(m.z) + dz;
        if z < 0 || z >= i32(P.nz) {
            continue;
        }
        let bz = t_o.z - f32(dz) * P.cell;
        for (var dy = -P.radius_y; dy <= P.radius_y; dy++) {
            var y = i32(m.y) + dy;
            var by = t_o.y - f32(dy) * P.cell_y;
            var fy = 1.0;
            if P.periodic_y == 1u {
                y = ((y % i32(P.ny)) + i32(P.ny)) % i32(P.ny);
            } else if y < 0 && (P.mirror & 2u) != 0u {
                // cell −1 − y seen across the plane y = 0
                y = -1 - y;
                by = t_o.y - f32(dy + 1) * P.cell_y;
                fy = -1.0;
            }
            if y < 0 || y >= i32(P.ny) {
                continue;
            }
            let yu = u32(y);
            let zu = u32(z);
            let x0 = u32(max(i32(m.x) - r, 0));
            let x1 = u32(min(i32(m.x) + r, i32(P.nx) - 1));
            let flip = vec2<f32>(1.0, fy);
            // fluid sources
            let fa = key_start[key(x0, yu, zu, 0u)];
            let fb = key_start[key(x1, yu, zu, 0u) + 1u];
            row(&s, fa, fb, t_o, t_v, t_p, by, bz, kind != 1u, with_diff, t_g, flip, fvisc);
            if kind == 0u {
                let ba = key_start[key(x0, yu, zu, 1u)];
                let bb = key_start[key(x1, yu, zu, 1u) + 1u];
                row(&s, ba, bb, t_o, t_v, t_p, by, bz, true, bound_diff, t_g, flip, bvisc);
            }
            // cells 0 … r − x − 1 seen across the plane x = 0
            let xm = r - i32(m.x) - 1;
            if (P.mirror & 1u) != 0u && xm >= 0 {
                let xe = u32(min(xm, i32(P.nx) - 1));
                let mflip = vec2<f32>(-1.0, fy);
                let ma = key_start[key(0u, yu, zu, 0u)];
                let mb = key_start[key(xe, yu, zu, 0u) + 1u];
                row(&s, ma, mb, t_o, t_v, t_p, by, bz, kind != 1u, with_diff, t_g, mflip, fvisc);
                if kind == 0u {
                    let na = key_start[key(0u, yu, zu, 1u)];
                    let nb = key_start[key(xe, yu, zu, 1u) + 1u];
                    row(&s, na, nb, t_o, t_v, t_p, by, bz, true, bound_diff, t_g, mflip, bvisc);
                }
            }
        }
    }
    var drho = (t_v.w + P.rho_base) * s.cont;
    if kind == 0u {
        drho += P.diffusion * s.diff;
    }
    out_acc[i] = vec4<f32>(s.ax, s.ay, s.az, drho);
    out_nu[i] = s.nu;
}
