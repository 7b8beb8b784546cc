// The symplectic step of the resident GPU state (gpu/integrate.rs), the same scheme as
// the host's Simulation::step (simulation.rs):
// - `props`: P/ρ², c, m and V = m/ρ of every particle for the pair kernel (Tait, eq. 8);
// - `dt_partial` / `dt_final`: the variable time step of eqs. (13)–(14) reduced over
//   the fluid, dt = CFL · min(√(h/|f|), h/(c + ν)), or the fixed one; a step shorter
//   than the floor freezes the run and is flagged;
// - `predict`: velocity and density at n are saved, v^{n+½} = v^n + ½dt a^n, r^{n+½} = r^n + ½dt v^n,
//   ρ^{n+½} = ρ^n + ½dt Dρ^n (boundary particles: density only, floored at ρ₀ if asked);
// - `correct`: v^{n+1} = v^n + dt a^{n+½}, r^{n+1} = r^{n+½} + ½dt v^{n+1},
//   ρ^{n+1} = ρ^n + dt Dρ^{n+½};
// - `boundaries`: damping zones (v ← v·exp(−σ ξ² dt), damping.rs) and the start's
//   settling (v ← v·exp(−σ dt) while t < its time, scheme.rs), then reflection at
//   the symmetry planes (the periodic wrap happens in the next binning);
// - `check`: non-finite values and density outside the band (every particle), fluid
//   outside the domain or faster than the speed limit flag the step and the particle;
// - `advance`: step count and time, gravity at the new time, and the freeze once
//   something was flagged;
// - `gravity_now` / `gravity_half`: the gravity ratio the next evaluation's Fourtakas
//   term uses (gravity ramped in).
// Densities are stored as ρ − ρ₀ and positions as offsets from their cell's corner.

struct StepParams {
    n: u32,
    row_width: u32,
    groups: u32,
    floor_boundary: u32,
    h: f32,
    cfl: f32,
    // > 0: a fixed step
    fixed_dt: f32,
    dt_visc: f32,
    gravity: f32,
    rho0: f32,
    b: f32,
    c0: f32,
    gamma: f32,
    dt_floor: f32,
    // the density band as ρ − ρ₀
    band_lo: f32,
    band_hi: f32,
    cell: f32,
    ext_x: f32,
    ext_y: f32,
    ext_z: f32,
    cell_y: f32,
    // 1: periodic in y (no domain check along y)
    periodic_y: u32,
    // bit 0: a symmetry plane at x = 0, bit 1 at y = 0
    mirror: u32,
    zones: u32,
    // the gravity ramp's duration, 0 without
    ramp: f32,
    // the square of the fastest fluid speed allowed
    max_speed2: f32,
    // the start's settling (Settling, scheme.rs): its end and rate, 0 without
    settle_time: f32,
    settle_rate: f32,
}

// `Clock` and `NONE`: clock.wgsl, prepended (integrate.rs).

@group(0) @binding(0) var<uniform> K: StepParams;
@group(0) @binding(1) var<storage, read_write> clock: Clock;
// (cell x, y, z, kind)
@group(0) @binding(2) var<storage, read_write> cell: array<vec4<i32>>;
// (offset, cell x as f32)
@group(0) @binding(3) var<storage, read_write> pos: array<vec4<f32>>;
// (velocity, ρ − ρ₀)
@group(0) @binding(4) var<storage, read_write> vel: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> mass: array<f32>;
// (velocity at n, ρ − ρ₀ at n)
@group(0) @binding(6) var<storage, read_write> vel0: array<vec4<f32>>;
// pair kernel output (acceleration without gravity, dρ/dt), and ν
@group(0) @binding(7) var<storage, read_write> acc: array<vec4<f32>>;
@group(0) @binding(8) var<storage, read_write> nu: array<f32>;
// (P/ρ², c, m, V)
@group(0) @binding(9) var<storage, read_write> props: array<vec4<f32>>;
// (largest |f| of a workgroup, smallest h/(c + ν))
@group(0) @binding(10) var<storage, read_write> partials: array<vec2<f32>>;
// the step of each batch entry
@group(0) @binding(11) var<storage, read_write> dts: array<f32>;
// (first flagged step, smallest flagged identity, reasons: 1 state, 2 time step)
@group(0) @binding(12) var<storage, read_write> flags: array<atomic<u32>, 4>;
@group(0) @binding(13) var<storage, read_write> ids: array<u32>;
// damping zones (axis, start, end, σ_max), positions from the grid's origin
@group(0) @binding(14) var<storage, read_write> zones: array<vec4<f32>>;
// [0].x: gravity over its full value for the next evaluation, read by the pair kernel
// (the Fourtakas term scales with it)
@group(0) @binding(15) var<storage, read_write> gravity_ratio: array<vec4<f32>>;

const PI: f32 = 3.14159265358979;

// gravity at time t, ramped in as Simulation::gravity_at does
fn gravity_at(t: f32) -> f32 {
    if K.ramp > 0.0 && t < K.ramp {
        let s = t / K.ramp;
        return K.gravity * 0.5 * (sin(PI * (s - 0.5)) + 1.0);
    }
    return K.gravity;
}

@compute @workgroup_size(1)
fn gravity_now() {
    gravity_ratio[0] = vec4<f32>(clock.g0 / K.gravity, 0.0, 0.0, 0.0);
}

@compute @workgroup_size(1)
fn gravity_half() {
    gravity_ratio[0] = vec4<f32>(clock.g1 / K.gravity, 0.0, 0.0, 0.0);
}

fn index(gid: vec3<u32>) -> u32 {
    return gid.y * K.row_width + gid.x;
}

// (ρ/ρ₀)^γ − 1 from e = (ρ − ρ₀)/ρ₀ without cancellation for γ = 7
fn compression(e: f32) -> f32 {
    if K.gamma == 7.0 {
        return e * (7.0 + e * (21.0 + e * (35.0 + e * (35.0 + e * (21.0 + e * (7.0 + e))))));
    }
    return pow(1.0 + e, K.gamma) - 1.0;
}

@compute @workgroup_size(64)
fn props_of(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= K.n {
        return;
    }
    let d = vel[i].w;
    let rho = K.rho0 + d;
    let e = d / K.rho0;
    let p = K.b * compression(e);
    var c: f32;
    if K.gamma == 7.0 {
        let r = 1.0 + e;
        c = K.c0 * r * r * r;
    } else {
        c = K.c0 * pow(1.0 + e, 0.5 * (K.gamma - 1.0));
    }
    let m = mass[i];
    props[i] = vec4<f32>(p / (rho * rho), c, m, m / rho);
}

var<workgroup> wf: array<f32, 256>;
var<workgroup> wc: array<f32, 256>;

const HUGE: f32 = 3.0e38;

// the workgroup's largest f and smallest cv into wf[0] and wc[0] (every invocation
// calls it: it holds barriers)
fn reduce(lane: u32, f: f32, cv: f32) {
    wf[lane] = f;
    wc[lane] = cv;
    workgroupBarrier();
    for (var s = 128u; s > 0u; s >>= 1u) {
        if lane < s {
            wf[lane] = max(wf[lane], wf[lane + s]);
            wc[lane] = min(wc[lane], wc[lane + s]);
        }
        workgroupBarrier();
    }
}

@compute @workgroup_size(256)
fn dt_partial(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let group = wid.y * nwg.x + wid.x;
    let i = group * 256u + lid.x;
    var f = 0.0;
    var cv = HUGE;
    if i < K.n && cell[i].w == 0 {
        let a = acc[i];
        let az = a.z - clock.g0;
        f = sqrt(a.x * a.x + a.y * a.y + az * az);
        cv = K.h / (props[i].y + nu[i]);
    }
    reduce(lid.x, f, cv);
    if lid.x == 0u && group < K.groups {
        partials[group] = vec2<f32>(wf[0], wc[0]);
    }
}

@compute @workgroup_size(256)
fn dt_final(@builtin(local_invocation_id) lid: vec3<u32>) {
    var f = 0.0;
    var cv = HUGE;
    for (var g = lid.x; g < K.groups; g += 256u) {
        let p = partials[g];
        f = max(f, p.x);
        cv = min(cv, p.y);
    }
    reduce(lid.x, f, cv);
    if lid.x != 0u || clock.frozen != 0u {
        return;
    }
    var dt = K.fixed_dt;
    if dt <= 0.0 {
        var dt_f = HUGE;
        if wf[0] > 0.0 {
            dt_f = sqrt(K.h / wf[0]);
        }
        var c = wc[0];
        if c >= HUGE {
            // no fluid: the acoustic limit at rest
            c = K.h / K.c0;
        }
        dt = min(K.cfl * min(dt_f, c), K.dt_visc);
    }
    clock.dt = dt;
    clock.g1 = gravity_at((clock.t_hi + 0.5 * dt) + clock.t_lo);
    dts[clock.in_batch] = dt;
    // `!(dt >= floor)` also catches NaN
    if !(dt >= K.dt_floor) {
        atomicMin(&flags[0], clock.step);
        atomicOr(&flags[2], 2u);
        clock.frozen = 1u;
    }
}

@compute @workgroup_size(64)
fn predict(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= K.n || clock.frozen != 0u {
        return;
    }
    let h = 0.5 * clock.dt;
    let p = pos[i];
    let v = vel[i];
    let a = acc[i];
    vel0[i] = v;
    var d = v.w + h * a.w;
    if cell[i].w != 0 {
        if K.floor_boundary != 0u && d < 0.0 {
            d = 0.0;
        }
        vel[i] = vec4<f32>(v.xyz, d);
        return;
    }
    let nv = v.xyz + h * vec3<f32>(a.x, a.y, a.z - clock.g0);
    pos[i] = vec4<f32>(p.xyz + h * v.xyz, p.w);
    vel[i] = vec4<f32>(nv, d);
}

@compute @workgroup_size(64)
fn correct(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= K.n || clock.frozen != 0u {
        return;
    }
    let dt = clock.dt;
    let v0 = vel0[i];
    let a = acc[i];
    var d = v0.w + dt * a.w;
    if cell[i].w != 0 {
        if K.floor_boundary != 0u && d < 0.0 {
            d = 0.0;
        }
        vel[i] = vec4<f32>(vel[i].xyz, d);
        return;
    }
    let nv = v0.xyz + dt * vec3<f32>(a.x, a.y, a.z - clock.g1);
    let p = pos[i];
    pos[i] = vec4<f32>(p.xyz + 0.5 * dt * nv, p.w);
    vel[i] = vec4<f32>(nv, d);
}

// position from the grid's origin
fn absolute(c: vec4<i32>, p: vec4<f32>) -> vec3<f32> {
    return vec3<f32>(f32(c.x) * K.cell, f32(c.y) * K.cell_y, f32(c.z) * K.cell) + p.xyz;
}

@compute @workgroup_size(64)
fn boundaries(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= K.n || clock.frozen != 0u || cell[i].w != 0 {
        return;
    }
    let c = cell[i];
    var p = pos[i];
    var v = vel[i];
    let x = absolute(c, p);
    var f = 1.0;
    for (var z = 0u; z < K.zones; z++) {
        let zone = zones[z];
        let xi = clamp((x[u32(zone.x)] - zone.y) / (zone.z - zone.y), 0.0, 1.0);
        if xi > 0.0 {
            f *= exp(-zone.w * xi * xi * clock.dt);
        }
    }
    // the start's settling, over the step that began at t (advance moves t after this)
    if clock.t_hi + clock.t_lo < K.settle_time {
        f *= exp(-K.settle_rate * clock.dt);
    }
    if f < 1.0 {
        v = vec4<f32>(v.xyz * f, v.w);
    }
    // reflection across a symmetry plane: the offset is rewritten so that the
    // position is mirrored, the next binning finds its cell
    if (K.mirror & 1u) != 0u && x.x < 0.0 {
        p.x = -x.x - f32(c.x) * K.cell;
        v.x = -v.x;
    }
    if (K.mirror & 2u) != 0u && x.y < 0.0 {
        p.y = -x.y - f32(c.y) * K.cell_y;
        v.y = -v.y;
    }
    pos[i] = p;
    vel[i] = v;
}

fn finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

@compute @workgroup_size(64)
fn check(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = index(gid);
    if i >= K.n || clock.frozen != 0u {
        return;
    }
    let c = cell[i];
    let p = pos[i];
    let v = vel[i];
    var bad = !(finite(p.x) && finite(p.y) && finite(p.z) && finite(v.x) && finite(v.y)
        && finite(v.z) && finite(v.w));
    if !bad {
        bad = v.w < K.band_lo || v.w > K.band_hi;
    }
    if c.w == 0 && !bad {
        let x = absolute(c, p);
        var outside = x.x < 0.0 || x.z < 0.0 || x.x > K.ext_x || x.z > K.ext_z;
        if K.periodic_y == 0u {
            outside = outside || x.y < 0.0 || x.y > K.ext_y;
        }
        bad = outside || dot(v.xyz, v.xyz) > K.max_speed2;
    }
    if bad {
        atomicMin(&flags[0], clock.step);
        atomicMin(&flags[1], ids[i]);
        atomicOr(&flags[2], 1u);
    }
}

@compute @workgroup_size(1)
fn advance() {
    if clock.frozen != 0u {
        return;
    }
    clock.step += 1u;
    clock.in_batch += 1u;
    // t += dt without losing dt's digits to t's size
    let dt = clock.dt;
    let sum = clock.t_hi + dt;
    let back = sum - clock.t_hi;
    clock.t_lo += (clock.t_hi - (sum - back)) + (dt - back);
    clock.t_hi = sum;
    clock.g0 = gravity_at(clock.t_hi + clock.t_lo);
    if atomicLoad(&flags[0]) != NONE {
        clock.frozen = 1u;
    }
}
