//! The modified dynamic boundary condition (mDBC, English et al. 2022, Comp. Part.
//! Mech.): instead of integrating the continuity equation, a boundary particle takes
//! the density the fluid has at its ghost node — its mirror image across the wall —
//! extrapolated back to its own position with the fluid's density gradient there:
//! ρ_k = ρ_g + (x_k − x_g)·∇ρ_g.
//!
//! ρ_g and ∇ρ_g come from a first-order consistent SPH interpolation over the fluid
//! particles around the ghost node (Liu & Liu 2006): with d_j = x_j − x_g and
//! G_j = ∇_g W(x_g − x_j), solve
//!   [Σ V W,   Σ V W d ] [ρ_g ]   [Σ m W]
//!   [Σ V G,   Σ V G⊗d ] [∇ρ_g] = [Σ m G].
//! Where that system is ill-conditioned (few fluid particles, as near the free surface)
//! the Shepard value Σ m W / Σ V W is taken with no gradient; with no fluid near the
//! ghost at all, the particle keeps ρ₀ (no pressure).
//!
//! Boundary pressures then follow the fluid's pressure field at once — hydrostatic
//! pressure on a moving hull included — where under plain DBC they lag behind it
//! through the continuity equation.

use rayon::prelude::*;

use crate::cpu::pairs::{Simd, simd};
use crate::cpu::view::View;
use crate::kernel::Wendland;
use crate::particles::{Kind, Particles};

/// Solves the 4×4 system by Gaussian elimination with partial pivoting; `None` when a
/// pivot is below `tol` (relative to the largest entry of its column).
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4], tol: f64) -> Option<[f64; 4]> {
    for c in 0..4 {
        let scale = (c..4).map(|r| a[r][c].abs()).fold(0.0, f64::max);
        let p = (c..4).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= tol * scale.max(f64::MIN_POSITIVE) || a[p][c] == 0.0 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..4 {
            let f = a[r][c] / a[c][c];
            for k in c..4 {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 4];
    for c in (0..4).rev() {
        let s: f64 = (c + 1..4).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// The 2-D form of the ghost node's system: in the x–z plane every d_j has no y
/// component, so the y row and column of the 4×4 matrix vanish and it is singular.
/// A unit y diagonal decouples ∂ρ/∂y, which comes out as zero (its right-hand side is
/// zero too), and leaves the 3×3 system of ρ_g and the in-plane gradient.
pub(crate) fn planar_system(a: &mut [[f64; 4]; 4]) {
    for k in 0..4 {
        a[2][k] = 0.0;
        a[k][2] = 0.0;
    }
    a[2][2] = 1.0;
}

/// Lanes of the ghost-node sums: one AVX-512 register of f64.
const LANES: usize = 8;

/// The sums of the ghost node's 4×4 system, lane by lane: Σ V W, Σ V W d, Σ V F d,
/// Σ V F d⊗d (symmetric: xx, xy, xz, yy, yz, zz), Σ m W, Σ m F d, where F d = ∇_g W in
/// units of 1/h.
struct GhostSums {
    vw: [f64; LANES],
    vwd: [[f64; LANES]; 3],
    vfd: [[f64; LANES]; 3],
    vfdd: [[f64; LANES]; 6],
    mw: [f64; LANES],
    mfd: [[f64; LANES]; 3],
}

impl GhostSums {
    fn new() -> Self {
        Self {
            vw: [0.0; LANES],
            vwd: [[0.0; LANES]; 3],
            vfd: [[0.0; LANES]; 3],
            vfdd: [[0.0; LANES]; 6],
            mw: [0.0; LANES],
            mfd: [[0.0; LANES]; 3],
        }
    }

    /// The system's matrix and right-hand side, the lanes summed.
    fn system(&self) -> ([[f64; 4]; 4], [f64; 4]) {
        let s = |a: &[f64; LANES]| a.iter().sum::<f64>();
        let (vwd, vfd, mfd) = (
            self.vwd.each_ref().map(s),
            self.vfd.each_ref().map(s),
            self.mfd.each_ref().map(s),
        );
        let vfdd = self.vfdd.each_ref().map(s);
        (
            [
                [s(&self.vw), vwd[0], vwd[1], vwd[2]],
                [vfd[0], vfdd[0], vfdd[1], vfdd[2]],
                [vfd[1], vfdd[1], vfdd[3], vfdd[4]],
                [vfd[2], vfdd[2], vfdd[4], vfdd[5]],
            ],
            [s(&self.mw), mfd[0], mfd[1], mfd[2]],
        )
    }
}

/// One chunk of `LANES` fluid sources of a stencil row, as the view holds them: cell x
/// index and offsets in the cell, volume and mass.
struct GhostChunk {
    cx: [f32; LANES],
    ox: [f32; LANES],
    oy: [f32; LANES],
    oz: [f32; LANES],
    vol: [f32; LANES],
    mass: [f32; LANES],
}

/// Where the ghost node lies: its cell's x index, its offsets in its cell, the row's
/// whole-cell offsets in y and z, and the kernel.
struct GhostNode {
    gcx: f64,
    go0: f64,
    by: f64,
    bz: f64,
    side: f64,
    inv_h: f64,
    kernel: Wendland,
}

/// Adds one chunk to the sums, branch-free: a source at q ≥ 2 (the padding included)
/// is taken at q = 2, where W and its gradient vanish, and adds exactly nothing.
#[inline(always)]
fn ghost_lanes(g: &GhostNode, c: &GhostChunk, acc: &mut GhostSums) {
    let mut d = [[0.0f64; LANES]; 3];
    let mut q2 = [0.0f64; LANES];
    let mut near = 0u32;
    for l in 0..LANES {
        // d = x_j − g in units of h
        d[0][l] = ((c.cx[l] as f64 - g.gcx) * g.side + c.ox[l] as f64 - g.go0) * g.inv_h;
        d[1][l] = (c.oy[l] as f64 + g.by) * g.inv_h;
        d[2][l] = (c.oz[l] as f64 + g.bz) * g.inv_h;
        q2[l] = d[0][l] * d[0][l] + d[1][l] * d[1][l] + d[2][l] * d[2][l];
        near |= (q2[l] < 4.0) as u32;
    }
    // most chunks of a stencil row hold no source within the support: skip them
    if near == 0 {
        return;
    }
    for l in 0..LANES {
        // q clamped to 2 gives exactly zero; ∇_g W = (g − x_j) (1/r) dW/dr =
        // −d h (1/r) dW/dr, which is d f in units of 1/h
        let (w, f) = g.kernel.w_and_scaled_gradient(q2[l].sqrt().min(2.0));
        let (vol, m) = (c.vol[l] as f64, c.mass[l] as f64);
        let (a, b) = (vol * w, vol * f);
        acc.vw[l] += a;
        acc.mw[l] += m * w;
        for k in 0..3 {
            acc.vwd[k][l] += a * d[k][l];
            acc.vfd[k][l] += b * d[k][l];
            acc.mfd[k][l] += m * f * d[k][l];
        }
        acc.vfdd[0][l] += b * d[0][l] * d[0][l];
        acc.vfdd[1][l] += b * d[0][l] * d[1][l];
        acc.vfdd[2][l] += b * d[0][l] * d[2][l];
        acc.vfdd[3][l] += b * d[1][l] * d[1][l];
        acc.vfdd[4][l] += b * d[1][l] * d[2][l];
        acc.vfdd[5][l] += b * d[2][l] * d[2][l];
    }
}

/// The sums over one stencil row of fluid sources, `LANES` at a time; the last chunk
/// is padded with sources far away in x, of zero mass and volume.
#[inline(always)]
fn ghost_row(view: &View, range: std::ops::Range<usize>, g: &GhostNode, acc: &mut GhostSums) {
    let mut j = range.start;
    let end = range.end;
    macro_rules! arr {
        ($v:expr) => {
            *<&[f32; LANES]>::try_from(&$v[j..j + LANES]).expect("chunk of LANES")
        };
    }
    while j + LANES <= end {
        let chunk = GhostChunk {
            cx: arr!(view.cx),
            ox: arr!(view.ox),
            oy: arr!(view.oy),
            oz: arr!(view.oz),
            vol: arr!(view.vol),
            mass: arr!(view.mass),
        };
        ghost_lanes(g, &chunk, acc);
        j += LANES;
    }
    if j < end {
        let mut chunk = GhostChunk {
            cx: [-1.0e6; LANES],
            ox: [0.0; LANES],
            oy: [0.0; LANES],
            oz: [0.0; LANES],
            vol: [0.0; LANES],
            mass: [0.0; LANES],
        };
        for (l, i) in (j..end).enumerate() {
            chunk.cx[l] = view.cx[i];
            chunk.ox[l] = view.ox[i];
            chunk.oy[l] = view.oy[i];
            chunk.oz[l] = view.oz[i];
            chunk.vol[l] = view.vol[i];
            chunk.mass[l] = view.mass[i];
        }
        ghost_lanes(g, &chunk, acc);
    }
}

/// What the ghost-node pass reads: the view of the fluid, the particles whose ghost
/// nodes it serves, the kernel and ρ₀.
struct GhostInputs<'a> {
    view: &'a View,
    parts: &'a Particles,
    kernel: Wendland,
    rho0: f64,
}

/// The density of boundary particle `i` from the fluid round its ghost node, or NaN
/// when it has none.
#[inline(always)]
fn ghost_density(inp: &GhostInputs<'_>, i: usize) -> f64 {
    let (view, parts) = (inp.view, inp.parts);
    let off = parts.ghost[i];
    if parts.kind[i] == Kind::Fluid || off == [0.0; 3] {
        return f64::NAN;
    }
    let grid = view.grid.expect("view built");
    let h = inp.kernel.h;
    let side = grid.cell;
    let x = parts.pos[i];
    let g = [x[0] + off[0], x[1] + off[1], x[2] + off[2]];
    let cell = grid.cell_of(g);
    let corner = grid.corner(cell);
    // the ghost's offsets in its cell; a source in the stencil row (dy, dz) lies in
    // the cell dy, dz away, so its offset from the ghost is its own offset plus
    // whole cells, all in units of h (q = |d| directly, no division per pair)
    let go = [g[0] - corner[0], g[1] - corner[1], g[2] - corner[2]];
    let r = grid.radius as i32;
    let mut node = GhostNode {
        gcx: cell[0] as f64,
        go0: go[0],
        by: 0.0,
        bz: 0.0,
        side,
        inv_h: 1.0 / h,
        kernel: inp.kernel,
    };
    let mut acc = GhostSums::new();
    for dz in -r..=r {
        node.bz = dz as f64 * side - go[2];
        for dy in -r..=r {
            node.by = dy as f64 * side - go[1];
            ghost_row(view, view.row(cell, dy, dz, false), &node, &mut acc);
        }
    }
    let (mut a, b) = acc.system();
    if a[0][0] < 0.05 {
        return inp.rho0;
    }
    if inp.kernel.dimensions.is_planar() {
        planar_system(&mut a);
    }
    match solve4(a, b, 1e-3) {
        // ∇ρ is per unit d/h: (x_k − g)·∇ρ = −(off/h)·∇ρ
        Some(s) => s[0] - (off[0] * s[1] + off[1] * s[2] + off[2] * s[3]) / h,
        None => b[0] / a[0][0],
    }
}

/// Densities of `out.len()` boundary particles from `first` on (NaN for those without
/// ghost nodes and for fluid particles).
#[inline(always)]
fn ghost_chunk_impl(inp: &GhostInputs<'_>, first: usize, out: &mut [f64]) {
    for (o, rho) in out.iter_mut().enumerate() {
        *rho = ghost_density(inp, first + o);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
unsafe fn ghost_chunk_avx512(inp: &GhostInputs<'_>, first: usize, out: &mut [f64]) {
    ghost_chunk_impl(inp, first, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn ghost_chunk_avx2(inp: &GhostInputs<'_>, first: usize, out: &mut [f64]) {
    ghost_chunk_impl(inp, first, out)
}

/// Particles per parallel task of the ghost-node sums.
const GHOST_CHUNK: usize = 64;

/// Densities of the boundary particles that have ghost nodes, by master index (NaN for
/// the others), from the fluid in `view`. The sums over each stencil row run `LANES`
/// sources at a time, compiled for the instruction set the pair loop uses.
pub fn ghost_densities(
    view: &View,
    parts: &Particles,
    kernel: &Wendland,
    rho0: f64,
    out: &mut Vec<f64>,
) {
    out.clear();
    out.resize(parts.len(), f64::NAN);
    let inp = GhostInputs {
        view,
        parts,
        kernel: *kernel,
        rho0,
    };
    out.par_chunks_mut(GHOST_CHUNK)
        .enumerate()
        .for_each(|(c, slot)| {
            let first = c * GHOST_CHUNK;
            #[cfg(target_arch = "x86_64")]
            match simd() {
                // SAFETY: simd() found AVX-512F/VL (and so AVX2 and FMA) on this CPU.
                Simd::Avx512 => return unsafe { ghost_chunk_avx512(&inp, first, slot) },
                // SAFETY: simd() found AVX2 and FMA on this CPU.
                Simd::Avx2 => return unsafe { ghost_chunk_avx2(&inp, first, slot) },
                Simd::Baseline => {}
            }
            ghost_chunk_impl(&inp, first, slot)
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_system_and_refuses_a_singular_one() {
        let a = [
            [4.0, 1.0, 0.0, 0.0],
            [1.0, 3.0, 1.0, 0.0],
            [0.0, 1.0, 2.0, 1.0],
            [0.0, 0.0, 1.0, 5.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b: Vec<f64> = a
            .iter()
            .map(|r| r.iter().zip(&x).map(|(p, q)| p * q).sum())
            .collect();
        let s = solve4(a, [b[0], b[1], b[2], b[3]], 1e-12).unwrap();
        for k in 0..4 {
            assert!((s[k] - x[k]).abs() < 1e-12);
        }
        let mut sing = a;
        sing[3] = sing[2];
        assert!(solve4(sing, [1.0; 4], 1e-9).is_none());
    }

    /// A fluid block over a four-layer floor (z < 0), its density a linear field: the
    /// first-order consistent interpolation at each ghost node and the extrapolation
    /// back to the wall particle reproduce the field at the wall particle exactly (to
    /// the view's f32 rounding), whatever part of the kernel support is filled. With the
    /// gradient term's sign flipped the largest error is 7 kg/m³.
    #[test]
    fn ghost_densities_reproduce_a_linear_density_field_at_the_wall() {
        let dx = 0.1;
        let kernel = Wendland::new(2.0 * dx);
        let field = |p: [f64; 3]| 1000.0 * (1.0 + 0.002 * p[0] - 0.003 * p[1] - 0.005 * p[2]);
        let mut parts = Particles::default();
        let lattice = |i: usize| 0.5 * dx + i as f64 * dx;
        for k in 0..12 {
            for j in 0..12 {
                for i in 0..12 {
                    let p = [lattice(i), lattice(j), lattice(k)];
                    parts.push(p, field(p), 1000.0 * dx * dx * dx, Kind::Fluid);
                }
            }
        }
        let mut walls = Vec::new();
        for layer in 0..4 {
            for j in 0..12 {
                for i in 0..12 {
                    let p = [lattice(i), lattice(j), -lattice(layer)];
                    let w = parts.push(p, 1000.0, 1000.0 * dx * dx * dx, Kind::Wall);
                    // mirror image across the floor z = 0
                    parts.ghost[w] = [0.0, 0.0, -2.0 * p[2]];
                    walls.push(w);
                }
            }
        }
        let eos = crate::eos::Tait::new(1000.0, 20.0, 7.0);
        let mut view = View::default();
        view.build(&parts, &[], &eos, kernel.support(), 1).unwrap();
        let mut rho = Vec::new();
        ghost_densities(&view, &parts, &kernel, 1000.0, &mut rho);
        let mut worst = 0.0f64;
        for &w in &walls {
            worst = worst.max((rho[w] - field(parts.pos[w])).abs());
        }
        assert!(worst < 2e-3, "largest error {worst} kg/m³");
        // the fluid's own entries are left unset
        assert!(rho[0].is_nan());
    }

    /// The same in 2-D: a block in the x–z plane over a four-layer floor and beside a
    /// four-layer wall at x = 0 (the corner's particles mirrored through the corner),
    /// a linear density field in x and z. The reduced 3×3 system reproduces it at every
    /// wall particle; the 4×4 system, singular in the plane, would fall back on the
    /// Shepard value and miss the field's gradient (errors of several kg/m³).
    #[test]
    fn ghost_densities_reproduce_a_linear_density_field_in_two_dimensions() {
        let dx = 0.1;
        let kernel = Wendland::in_dimensions(2.0 * dx, crate::dimensions::Dimensions::Two);
        let field = |p: [f64; 3]| 1000.0 * (1.0 + 0.002 * p[0] - 0.005 * p[2]);
        let mut parts = Particles::default();
        let lattice = |i: i64| 0.5 * dx + i as f64 * dx;
        let mass = 1000.0 * dx * dx;
        for k in 0..12 {
            for i in 0..12 {
                let p = [lattice(i), 0.0, lattice(k)];
                parts.push(p, field(p), mass, Kind::Fluid);
            }
        }
        let mut walls = Vec::new();
        for k in -4..12 {
            for i in -4..12 {
                if i >= 0 && k >= 0 {
                    continue;
                }
                let p = [lattice(i), 0.0, lattice(k)];
                let w = parts.push(p, 1000.0, mass, Kind::Wall);
                let gx = if p[0] < 0.0 { -2.0 * p[0] } else { 0.0 };
                let gz = if p[2] < 0.0 { -2.0 * p[2] } else { 0.0 };
                parts.ghost[w] = [gx, 0.0, gz];
                walls.push(w);
            }
        }
        let eos = crate::eos::Tait::new(1000.0, 20.0, 7.0);
        let mut view = View::default();
        view.build(&parts, &[], &eos, kernel.support(), 1).unwrap();
        let mut rho = Vec::new();
        ghost_densities(&view, &parts, &kernel, 1000.0, &mut rho);
        let worst = walls
            .iter()
            .map(|&w| (rho[w] - field(parts.pos[w])).abs())
            .fold(0.0f64, f64::max);
        assert!(worst < 2e-3, "largest error {worst} kg/m³");
    }
}
