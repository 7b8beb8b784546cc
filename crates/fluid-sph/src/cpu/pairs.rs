//! The pair loops: each target particle gathers its own neighbours (no atomics,
//! deterministic, the structure the GPU backend shares), over contiguous stencil rows
//! of the sorted view, a fixed number of lanes at a time so the compiler vectorises the
//! arithmetic. Lanes past a row's end are padded with a far-away dummy that
//! contributes exactly zero, so there are no branches in the loop.
//!
//! Per pair (r = x_i − x_j, v = v_i − v_j, ∇_iW = r·F(r), F = (1/r) dW/dr):
//! - continuity (eq. 6):      dρ_i/dt = ρ_i Σ_j V_j v·∇_iW
//! - density diffusion:       + 2δ h c₀ Σ_j (ρ_j − ρ_i − ρ^H_ji) (−F) r²/(r² + η²) V_j,
//!   fluid neighbours only (boundary ones too with `diffuse_with_boundary`);
//!   ρ^H_ji = (ρ₀ g / c₀²) (z_i − z_j) for Fourtakas et al. (2019), the first-order
//!   form of their hydrostatic density difference, 0 for Molteni–Colagrossi; for
//!   Antuono et al. (2010) ρ^H_ji = ½(⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·(x_j − x_i) with the
//!   renormalised gradients of [`crate::cpu::density_gradient`];
//! - momentum (eq. 7):        dv_i/dt = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j² + Π_ij) ∇_iW + g,
//!   Π_ij = −α c̄ μ/ρ̄, μ = h min(v·r, 0)/(r² + η²) (Monaghan's artificial viscosity);
//! - laminar viscosity (optional, Lo & Shao 2002): + Σ_j m_j 4ν₀ (r·∇_iW) v /
//!   ((ρ_i + ρ_j)(r² + η²));
//! - viscous time-step term:  ν_i = max_j |h v·r/(r² + η²)| (eq. 13).
//!
//! Fluid targets see fluid and boundary neighbours; boundary targets see fluid only
//! (DBC, §2.2: walls obey continuity); body targets also sum the momentum terms, which
//! by eq. (16) is the fluid force per unit mass on the body particle (no gravity).

use crate::cpu::view::View;
use crate::particles::Kind;

/// Lanes per chunk of the pair loop (AVX2 width for f32).
pub const LANES: usize = 8;

/// Constants of the pair terms, in f32.
#[derive(Debug, Clone, Copy)]
pub struct PairConstants {
    /// h.
    pub h: f32,
    /// 1/h.
    pub inv_h: f32,
    /// Gradient constant: F(r) = gc (1 − q/2)³.
    pub gc: f32,
    /// η² = 0.01 h².
    pub eta2: f32,
    /// Artificial viscosity α.
    pub alpha: f32,
    /// 4 ν₀ of the laminar viscosity term, 0 without.
    pub laminar4: f32,
    /// Factor on α and 4ν₀ in fluid–boundary pairs (`fluid.boundary_viscosity`).
    pub boundary_viscosity: f32,
    /// 2 δ h c₀, or 0 without diffusion.
    pub diffusion: f32,
    /// ρ₀ g / c₀² for Fourtakas, 0 for Molteni and Antuono.
    pub hydrostatic: f32,
    /// Antuono's diffusion: the view carries renormalised density gradients.
    pub gradient_diffusion: bool,
    /// Diffusion also over the boundary neighbours of fluid targets
    /// (`fluid.diffuse_with_boundary`).
    pub diffuse_with_boundary: bool,
    /// Cell side.
    pub cell: f32,
    /// Stencil half-width in cells.
    pub radius: i32,
    /// (2h)², the squared support radius.
    pub support2: f32,
    /// A native 2-D run (x–z plane): the renormalisation of Antuono's density
    /// gradients inverts the in-plane 2×2 block.
    pub planar: bool,
}

impl PairConstants {
    /// The constants of fluid–boundary pairs: α and 4ν₀ scaled by
    /// `boundary_viscosity`, the same from the fluid's side and the body's.
    pub fn for_boundary_pairs(&self) -> Self {
        Self {
            alpha: self.alpha * self.boundary_viscosity,
            laminar4: self.laminar4 * self.boundary_viscosity,
            ..*self
        }
    }
}

/// What a target's sums give.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairSums {
    /// Acceleration from the pair terms (without gravity); for body particles the fluid
    /// force per unit mass.
    pub acc: [f32; 3],
    /// dρ/dt.
    pub drho: f32,
    /// ν_i of eq. (13).
    pub nu: f32,
}

#[derive(Clone, Copy)]
struct Target {
    ox: f32,
    oy: f32,
    oz: f32,
    cx: f32,
    vx: f32,
    vy: f32,
    vz: f32,
    rho: f32,
    prs: f32,
    cs: f32,
    gx: f32,
    gy: f32,
    gz: f32,
}

struct Acc<const L: usize> {
    cont: [f32; L],
    ax: [f32; L],
    ay: [f32; L],
    az: [f32; L],
    diff: [f32; L],
    nu: [f32; L],
}

impl<const L: usize> Acc<L> {
    fn new() -> Self {
        Self {
            cont: [0.0; L],
            ax: [0.0; L],
            ay: [0.0; L],
            az: [0.0; L],
            diff: [0.0; L],
            nu: [0.0; L],
        }
    }
}

/// One chunk of L sources.
struct Chunk<'a, const L: usize> {
    ox: &'a [f32; L],
    oy: &'a [f32; L],
    oz: &'a [f32; L],
    cx: &'a [f32; L],
    vx: &'a [f32; L],
    vy: &'a [f32; L],
    vz: &'a [f32; L],
    rho: &'a [f32; L],
    prs: &'a [f32; L],
    cs: &'a [f32; L],
    mass: &'a [f32; L],
    vol: &'a [f32; L],
    gx: &'a [f32; L],
    gy: &'a [f32; L],
    gz: &'a [f32; L],
}

#[inline(always)]
fn pos(x: f32) -> f32 {
    if x > 0.0 { x } else { 0.0 }
}

#[inline(always)]
fn lanes<const L: usize, const MOM: bool, const DIFF: bool, const GRAD: bool, const VISC: bool>(
    t: &Target,
    by: f32,
    bz: f32,
    s: &Chunk<'_, L>,
    k: &PairConstants,
    acc: &mut Acc<L>,
) {
    let mut rx = [0.0f32; L];
    let mut ry = [0.0f32; L];
    let mut rz = [0.0f32; L];
    let mut r2 = [0.0f32; L];
    let mut near = 0u32;
    for l in 0..L {
        rx[l] = (t.ox - s.ox[l]) + (t.cx - s.cx[l]) * k.cell;
        ry[l] = by - s.oy[l];
        rz[l] = bz - s.oz[l];
        r2[l] = rx[l] * rx[l] + ry[l] * ry[l] + rz[l] * rz[l];
        near |= (r2[l] < k.support2) as u32;
    }
    // Most chunks of a stencil row hold no neighbour at all: skip them.
    if near == 0 {
        return;
    }
    for l in 0..L {
        let (rx, ry, rz, r2) = (rx[l], ry[l], rz[l], r2[l]);
        let q = r2.sqrt() * k.inv_h;
        let w = pos(1.0 - 0.5 * q);
        let fac = k.gc * w * w * w;
        let dvx = t.vx - s.vx[l];
        let dvy = t.vy - s.vy[l];
        let dvz = t.vz - s.vz[l];
        let vdr = dvx * rx + dvy * ry + dvz * rz;
        let inv = 1.0 / (r2 + k.eta2);
        acc.cont[l] += s.vol[l] * fac * vdr;
        if MOM {
            let mu = k.h * (if vdr < 0.0 { vdr } else { 0.0 }) * inv;
            let pi = -k.alpha * (t.cs + s.cs[l]) * mu / (t.rho + s.rho[l]);
            let coef = s.mass[l] * (t.prs + s.prs[l] + pi) * fac;
            acc.ax[l] -= coef * rx;
            acc.ay[l] -= coef * ry;
            acc.az[l] -= coef * rz;
            if VISC {
                let lam = s.mass[l] * k.laminar4 * r2 * fac * inv / (t.rho + s.rho[l]);
                acc.ax[l] += lam * dvx;
                acc.ay[l] += lam * dvy;
                acc.az[l] += lam * dvz;
            }
            let nu = (k.h * vdr * inv).abs();
            let nu = if w > 0.0 { nu } else { 0.0 };
            acc.nu[l] = if nu > acc.nu[l] { nu } else { acc.nu[l] };
        }
        if DIFF {
            let mut psi = s.rho[l] - t.rho - k.hydrostatic * rz;
            if GRAD {
                psi +=
                    0.5 * ((t.gx + s.gx[l]) * rx + (t.gy + s.gy[l]) * ry + (t.gz + s.gz[l]) * rz);
            }
            acc.diff[l] += psi * (-fac) * r2 * inv * s.vol[l];
        }
    }
}

#[inline(always)]
fn row<const L: usize, const MOM: bool, const DIFF: bool, const GRAD: bool, const VISC: bool>(
    view: &View,
    range: std::ops::Range<usize>,
    t: &Target,
    by: f32,
    bz: f32,
    k: &PairConstants,
    acc: &mut Acc<L>,
) {
    let mut j = range.start;
    let end = range.end;
    macro_rules! arr {
        ($v:expr) => {
            <&[f32; L]>::try_from(&$v[j..j + L]).expect("chunk of L")
        };
    }
    let zero = [0.0f32; L];
    while j + L <= end {
        let chunk = Chunk {
            ox: arr!(view.ox),
            oy: arr!(view.oy),
            oz: arr!(view.oz),
            cx: arr!(view.cx),
            vx: arr!(view.vx),
            vy: arr!(view.vy),
            vz: arr!(view.vz),
            rho: arr!(view.rho),
            prs: arr!(view.prs),
            cs: arr!(view.cs),
            mass: arr!(view.mass),
            vol: arr!(view.vol),
            gx: if GRAD { arr!(view.gx) } else { &zero },
            gy: if GRAD { arr!(view.gy) } else { &zero },
            gz: if GRAD { arr!(view.gz) } else { &zero },
        };
        lanes::<L, MOM, DIFF, GRAD, VISC>(t, by, bz, &chunk, k, acc);
        j += L;
    }
    if j < end {
        // Pad with a dummy far away in x: its kernel weight, mass and volume are zero.
        let m = end - j;
        let mut pad = [[0.0f32; L]; 15];
        for p in pad.iter_mut() {
            *p = [0.0; L];
        }
        pad[3] = [-1.0e6; L];
        pad[7] = [1.0; L];
        for l in 0..m {
            let i = j + l;
            pad[0][l] = view.ox[i];
            pad[1][l] = view.oy[i];
            pad[2][l] = view.oz[i];
            pad[3][l] = view.cx[i];
            pad[4][l] = view.vx[i];
            pad[5][l] = view.vy[i];
            pad[6][l] = view.vz[i];
            pad[7][l] = view.rho[i];
            pad[8][l] = view.prs[i];
            pad[9][l] = view.cs[i];
            pad[10][l] = view.mass[i];
            pad[11][l] = view.vol[i];
            if GRAD {
                pad[12][l] = view.gx[i];
                pad[13][l] = view.gy[i];
                pad[14][l] = view.gz[i];
            }
        }
        let chunk = Chunk {
            ox: &pad[0],
            oy: &pad[1],
            oz: &pad[2],
            cx: &pad[3],
            vx: &pad[4],
            vy: &pad[5],
            vz: &pad[6],
            rho: &pad[7],
            prs: &pad[8],
            cs: &pad[9],
            mass: &pad[10],
            vol: &pad[11],
            gx: &pad[12],
            gy: &pad[13],
            gz: &pad[14],
        };
        lanes::<L, MOM, DIFF, GRAD, VISC>(t, by, bz, &chunk, k, acc);
    }
}

#[inline(always)]
fn target_of<const GRAD: bool>(view: &View, i: usize) -> Target {
    Target {
        ox: view.ox[i],
        oy: view.oy[i],
        oz: view.oz[i],
        cx: view.cx[i],
        vx: view.vx[i],
        vy: view.vy[i],
        vz: view.vz[i],
        rho: view.rho[i],
        prs: view.prs[i],
        cs: view.cs[i],
        gx: if GRAD { view.gx[i] } else { 0.0 },
        gy: if GRAD { view.gy[i] } else { 0.0 },
        gz: if GRAD { view.gz[i] } else { 0.0 },
    }
}

#[inline(always)]
fn sums_of<const L: usize>(t: &Target, acc: &Acc<L>, k: &PairConstants) -> PairSums {
    let sum = |a: &[f32; L]| a.iter().sum::<f32>();
    PairSums {
        acc: [sum(&acc.ax), sum(&acc.ay), sum(&acc.az)],
        drho: t.rho * sum(&acc.cont) + k.diffusion * sum(&acc.diff),
        nu: acc
            .nu
            .iter()
            .fold(0.0f32, |a, &b| if b > a { b } else { a }),
    }
}

/// Sums of one target of any kind; `kb` holds the constants of its fluid–boundary
/// pairs ([`PairConstants::for_boundary_pairs`]).
#[inline(always)]
fn target<const L: usize, const DIFF: bool, const GRAD: bool, const VISC: bool>(
    view: &View,
    i: usize,
    k: &PairConstants,
    kb: &PairConstants,
) -> PairSums {
    let t = target_of::<GRAD>(view, i);
    let cell = view.cell[i];
    let mut acc = Acc::<L>::new();
    let kind = view.kind[i];
    for dz in -k.radius..=k.radius {
        for dy in -k.radius..=k.radius {
            let by = t.oy - dy as f32 * k.cell;
            let bz = t.oz - dz as f32 * k.cell;
            let fluid = view.row(cell, dy, dz, false);
            match kind {
                Kind::Fluid => {
                    row::<L, true, DIFF, GRAD, VISC>(view, fluid, &t, by, bz, k, &mut acc);
                    let bound = view.row(cell, dy, dz, true);
                    if DIFF && k.diffuse_with_boundary {
                        row::<L, true, true, false, VISC>(view, bound, &t, by, bz, kb, &mut acc);
                    } else {
                        row::<L, true, false, false, VISC>(view, bound, &t, by, bz, kb, &mut acc);
                    }
                }
                Kind::Body => {
                    row::<L, true, false, false, VISC>(view, fluid, &t, by, bz, kb, &mut acc)
                }
                Kind::Wall => {
                    row::<L, false, false, false, false>(view, fluid, &t, by, bz, k, &mut acc)
                }
            }
        }
    }
    let mut s = sums_of(&t, &acc, k);
    if kind != Kind::Fluid {
        // boundary particles get no diffusion; their ν is not used
        s.drho = t.rho * acc.cont.iter().sum::<f32>();
    }
    s
}

#[inline(always)]
fn chunk_impl(view: &View, first: usize, out: &mut [PairSums], n_real: usize, k: &PairConstants) {
    let diffusion = k.diffusion != 0.0;
    let viscous = k.laminar4 != 0.0;
    let gradient = k.gradient_diffusion;
    let kb = &k.for_boundary_pairs();
    for (o, slot) in out.iter_mut().enumerate() {
        let i = first + o;
        if view.src[i] as usize >= n_real {
            *slot = PairSums::default();
            continue;
        }
        *slot = match (diffusion, gradient, viscous) {
            (false, _, false) => target::<LANES, false, false, false>(view, i, k, kb),
            (false, _, true) => target::<LANES, false, false, true>(view, i, k, kb),
            (true, false, false) => target::<LANES, true, false, false>(view, i, k, kb),
            (true, false, true) => target::<LANES, true, false, true>(view, i, k, kb),
            (true, true, false) => target::<LANES, true, true, false>(view, i, k, kb),
            (true, true, true) => target::<LANES, true, true, true>(view, i, k, kb),
        };
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
unsafe fn chunk_avx512(
    view: &View,
    first: usize,
    out: &mut [PairSums],
    n_real: usize,
    k: &PairConstants,
) {
    chunk_impl(view, first, out, n_real, k)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn chunk_avx2(
    view: &View,
    first: usize,
    out: &mut [PairSums],
    n_real: usize,
    k: &PairConstants,
) {
    chunk_impl(view, first, out, n_real, k)
}

/// Instruction sets the pair loop can be compiled for at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Simd {
    Avx512,
    Avx2,
    Baseline,
}

/// The instruction set the pair loop runs with on this CPU: AVX-512 where present
/// (unless `HYDROELASTIC_NO_AVX512` is set), else AVX2 with FMA, else the portable loop.
/// One decision, made once per process and shared by the dispatches (the pair loop's
/// and mDBC's) and by the report.
pub(crate) fn simd() -> Simd {
    static LEVEL: std::sync::OnceLock<Simd> = std::sync::OnceLock::new();
    *LEVEL.get_or_init(detect_simd)
}

fn detect_simd() -> Simd {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512vl")
            && std::env::var_os("HYDROELASTIC_NO_AVX512").is_none()
        {
            return Simd::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            return Simd::Avx2;
        }
    }
    Simd::Baseline
}

/// Which instruction set the pair loop runs with (for reports).
pub fn simd_level() -> &'static str {
    match simd() {
        Simd::Avx512 => "avx512",
        Simd::Avx2 => "avx2",
        Simd::Baseline => "baseline",
    }
}

/// Evaluates the pair sums of view entries `first..first + out.len()`; ghosts get zero.
pub fn evaluate_chunk(
    view: &View,
    first: usize,
    out: &mut [PairSums],
    n_real: usize,
    k: &PairConstants,
) {
    #[cfg(target_arch = "x86_64")]
    match simd() {
        // SAFETY: simd() found AVX-512F/VL (and so AVX2 and FMA) on this CPU.
        Simd::Avx512 => return unsafe { chunk_avx512(view, first, out, n_real, k) },
        // SAFETY: simd() found AVX2 and FMA on this CPU.
        Simd::Avx2 => return unsafe { chunk_avx2(view, first, out, n_real, k) },
        Simd::Baseline => {}
    }
    chunk_impl(view, first, out, n_real, k)
}
