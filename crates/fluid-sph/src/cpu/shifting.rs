//! Particle shifting (Lind et al. 2012, J. Comput. Phys. 231, 1499; the Fickian form
//! DualSPHysics uses): after a step each fluid particle moves a little down the gradient
//! of the particle concentration, δr_i = −A h |v_i| dt ∇C_i with ∇C_i = Σ_j V_j ∇_iW_ij
//! over all neighbours (boundary particles included, so nothing is pushed into a wall).
//! It keeps the particle distribution regular where the flow strains it (round a moving
//! hull's corners and waterline) instead of letting disorder turn into noise.
//!
//! At the free surface the concentration gradient points out of the fluid and must not
//! be followed. A particle's divergence of position ∇·r_i = −Σ_j V_j r_ij·∇_iW_ij (3
//! inside, less where the kernel is cut by the surface) sorts the fluid in three:
//! - *surface* particles, ∇·r_i below [`Shifting::surface_threshold`], are not shifted;
//! - *near-surface* particles, those with a surface particle within the kernel's reach,
//!   are shifted only along the surface: the component of δr_i along the outward
//!   normal n_i = −∇(∇·r)_i/|∇(∇·r)_i| is removed (Lind et al.'s free-surface
//!   treatment, with the near-surface band of Sun et al. 2017, Comput. Phys. Commun.
//!   215, 32). Their cut kernels give them a concentration gradient towards the surface
//!   even on a perfect lattice: followed, it would push the layers under the surface
//!   up into it;
//! - the rest are shifted in full.
//!
//! The threshold depends on h/dx: on a lattice the surface layer has ∇·r = 2.03 and
//! the next 2.88 at h = 1.3 dx, 1.87 and 2.57 at h = 2 dx (in 2-D, where the bulk has
//! 2, less: [`lattice_divergence`] works it out for the kernel's dimensions).
//! [`Shifting::for_lattice`] puts it half-way between the two for the h and dx in use.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use crate::cpu::view::View;
use crate::ghosts::Ghost;
use crate::kernel::Wendland;
use crate::particles::{Kind, Particles};

/// Settings of the shifting.
#[derive(Debug, Clone, Copy)]
pub struct Shifting {
    /// The coefficient A of δr = −A h |v| dt ∇C.
    pub coefficient: f64,
    /// ∇·r below which a particle counts as free surface and is not shifted.
    pub surface_threshold: f64,
    /// Largest shift, as a fraction of h (a guard for violent flows).
    pub max_fraction_of_h: f64,
}

impl Shifting {
    /// Shifting with coefficient A for the kernel and spacing in use: the free-surface
    /// threshold half-way between the ∇·r of a lattice's surface layer and of the
    /// layer below it ([`lattice_divergence`]), and shifts of at most 0.1 h.
    pub fn for_lattice(coefficient: f64, kernel: &Wendland, dx: f64) -> Self {
        let surface = lattice_divergence(kernel, dx, 0);
        let below = lattice_divergence(kernel, dx, 1);
        Self {
            coefficient,
            surface_threshold: 0.5 * (surface + below),
            max_fraction_of_h: 0.1,
        }
    }
}

/// ∇·r of a particle in layer `layer` (0: the surface layer) under the flat free
/// surface of a half-space cubic lattice of spacing `dx`, at rest density (V = dx³);
/// for a 2-D kernel, of a square lattice in the x–z plane (V = dx², 2 deep inside).
pub fn lattice_divergence(kernel: &Wendland, dx: f64, layer: usize) -> f64 {
    let reach = (kernel.support() / dx).ceil() as i64;
    let support2 = kernel.support() * kernel.support();
    let volume = kernel.dimensions.lattice_volume(dx);
    let reach_y = if kernel.dimensions.is_planar() {
        0
    } else {
        reach
    };
    let mut div = 0.0;
    for a in -reach..=reach {
        for b in -reach_y..=reach_y {
            // neighbours from the surface layer (c = −layer above) down to the reach
            for c in -(layer as i64)..=reach {
                let r = [a as f64 * dx, b as f64 * dx, c as f64 * dx];
                let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                if r2 == 0.0 || r2 >= support2 {
                    continue;
                }
                div -= r2 * kernel.gradient_factor(r2.sqrt()) * volume;
            }
        }
    }
    div
}

/// The kernel's constants for the neighbour walks, in the pair loop's f32: the gradient
/// factor W'(r)/r = gc (1 − q/2)³ for q = r/h < 2.
#[derive(Clone, Copy)]
struct Walk {
    inv_h: f32,
    gc: f32,
    support2: f32,
    cell: f32,
    radius: i32,
}

impl Walk {
    fn new(view: &View, kernel: &Wendland) -> Self {
        let grid = view.grid.expect("view built");
        let h = kernel.h;
        Self {
            inv_h: (1.0 / h) as f32,
            gc: (-5.0 * kernel.alpha / (h * h)) as f32,
            support2: (kernel.support() * kernel.support()) as f32,
            cell: grid.cell as f32,
            radius: grid.radius as i32,
        }
    }

    /// Calls `row(range, bx, by, bz)` for each stencil row of view entry `vi` (fluid
    /// rows, and boundary rows with `boundary`): entry j of the range lies at
    /// r_ij = (bx − ox_j + (cx_i − cx_j) cell, by − oy_j, bz − oz_j) from vi, the pair
    /// loop's offsets within cells.
    fn rows(
        &self,
        view: &View,
        vi: usize,
        boundary: bool,
        mut row: impl FnMut(std::ops::Range<usize>, f32, f32, f32),
    ) {
        let ci = view.cell[vi];
        let sets: &[bool] = if boundary { &[false, true] } else { &[false] };
        for dz in -self.radius..=self.radius {
            for dy in -self.radius..=self.radius {
                let by = view.oy[vi] - dy as f32 * self.cell;
                let bz = view.oz[vi] - dz as f32 * self.cell;
                for &b in sets {
                    row(view.row(ci, dy, dz, b), view.ox[vi], by, bz);
                }
            }
        }
    }

    /// `visit(j, r_ij, F)` for every other entry j within the support of entry `vi`,
    /// with F = W'(r)/r, so that ∇_iW_ij = r_ij F.
    fn for_neighbours(
        &self,
        view: &View,
        vi: usize,
        boundary: bool,
        mut visit: impl FnMut(usize, [f32; 3], f32),
    ) {
        let cx = view.cx[vi];
        self.rows(view, vi, boundary, |range, bx, by, bz| {
            for j in range {
                let r = [
                    (bx - view.ox[j]) + (cx - view.cx[j]) * self.cell,
                    by - view.oy[j],
                    bz - view.oz[j],
                ];
                let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                if r2 >= self.support2 || r2 == 0.0 {
                    continue;
                }
                visit(j, r, self.factor(r2));
            }
        });
    }

    /// F = W'(r)/r at r² (zero from the support's edge on, so it may be computed for
    /// every entry of a row and masked).
    #[inline]
    fn factor(&self, r2: f32) -> f32 {
        let t = (1.0 - 0.5 * r2.sqrt() * self.inv_h).max(0.0);
        self.gc * t * t * t
    }

    /// ∇C_i = Σ_j V_j ∇_iW_ij and ∇·r_i = −Σ_j V_j r_ij·∇_iW_ij over all neighbours of
    /// entry `vi`, fluid and boundary: branch-free over each row, so it runs in lanes
    /// (the self-pair adds nothing, its r being zero).
    fn concentration(&self, view: &View, vi: usize) -> ([f64; 3], f64) {
        const LANES: usize = 8;
        let cx = view.cx[vi];
        // one partial sum per lane, so the compiler may run the lanes side by side
        // (a single f32 sum has an order it must keep)
        let mut acc = [[0.0f32; LANES]; 4];
        let mut add = |lane: usize, rx: f32, ry: f32, rz: f32, vol: f32| {
            let r2 = rx * rx + ry * ry + rz * rz;
            let f = if r2 < self.support2 {
                self.factor(r2) * vol
            } else {
                0.0
            };
            acc[0][lane] += rx * f;
            acc[1][lane] += ry * f;
            acc[2][lane] += rz * f;
            acc[3][lane] -= r2 * f;
        };
        self.rows(view, vi, true, |range, bx, by, bz| {
            let ox = &view.ox[range.clone()];
            let oy = &view.oy[range.clone()];
            let oz = &view.oz[range.clone()];
            let cxs = &view.cx[range.clone()];
            let vol = &view.vol[range];
            let whole = ox.len() / LANES * LANES;
            for base in (0..whole).step_by(LANES) {
                for lane in 0..LANES {
                    let j = base + lane;
                    add(
                        lane,
                        (bx - ox[j]) + (cx - cxs[j]) * self.cell,
                        by - oy[j],
                        bz - oz[j],
                        vol[j],
                    );
                }
            }
            for j in whole..ox.len() {
                add(
                    j - whole,
                    (bx - ox[j]) + (cx - cxs[j]) * self.cell,
                    by - oy[j],
                    bz - oz[j],
                    vol[j],
                );
            }
        });
        let sum = |a: &[f32; LANES]| a.iter().map(|&x| x as f64).sum::<f64>();
        ([sum(&acc[0]), sum(&acc[1]), sum(&acc[2])], sum(&acc[3]))
    }
}

/// The shift of every real particle (zero for boundary and free-surface particles,
/// along the surface only for near-surface ones) from the configuration in `view`,
/// whose periodic and mirrored images are `ghosts`, for a step of `dt`.
pub fn shifts(
    view: &View,
    ghosts: &[Ghost],
    parts: &Particles,
    kernel: &Wendland,
    s: &Shifting,
    dt: f64,
    out: &mut Vec<[f64; 3]>,
) {
    let h = kernel.h;
    let walk = Walk::new(view, kernel);
    let limit = s.max_fraction_of_h * h;
    let n = parts.len();
    // pass 1: concentration gradient and ∇·r of every real fluid particle
    let measures: Vec<([f64; 3], f64)> = (0..n)
        .into_par_iter()
        .map(|i| {
            if parts.kind[i] != Kind::Fluid {
                return ([0.0; 3], f64::INFINITY);
            }
            walk.concentration(view, view.view_of[i] as usize)
        })
        .collect();
    // the real particle of a view entry (ghosts copy one)
    let master = |j: usize| -> usize {
        let src = view.src[j] as usize;
        if src < n {
            src
        } else {
            ghosts[src - n].src as usize
        }
    };
    let div_of = |j: usize| measures[master(j)].1;
    // the near-surface band: every fluid particle within the reach of a surface one,
    // marked from the surface particles (a thin layer) rather than searched for by all
    let near: Vec<AtomicBool> = (0..n).map(|_| AtomicBool::new(false)).collect();
    (0..n).into_par_iter().for_each(|i| {
        if parts.kind[i] == Kind::Fluid && measures[i].1 < s.surface_threshold {
            walk.for_neighbours(view, view.view_of[i] as usize, false, |j, _, _| {
                near[master(j)].store(true, Ordering::Relaxed);
            });
        }
    });
    // pass 2: the shift, limited to the surface's plane near it
    out.clear();
    out.resize(n, [0.0; 3]);
    out.par_iter_mut().enumerate().for_each(|(i, d)| {
        let (grad, div) = measures[i];
        if parts.kind[i] != Kind::Fluid || div < s.surface_threshold {
            return;
        }
        let v = parts.vel[i];
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let scale = -s.coefficient * h * speed * dt;
        let mut shift = [scale * grad[0], scale * grad[1], scale * grad[2]];
        if near[i].load(Ordering::Relaxed) {
            // the outward normal is −∇(∇·r), by the SPH gradient over the fluid
            let mut grad_div = [0.0f64; 3];
            walk.for_neighbours(view, view.view_of[i] as usize, false, |j, rij, f| {
                let f = f as f64 * view.vol[j] as f64 * (div_of(j) - div);
                for a in 0..3 {
                    grad_div[a] += rij[a] as f64 * f;
                }
            });
            let g = norm(grad_div);
            if g > 0.0 {
                let along =
                    (shift[0] * grad_div[0] + shift[1] * grad_div[1] + shift[2] * grad_div[2])
                        / (g * g);
                for a in 0..3 {
                    shift[a] -= along * grad_div[a];
                }
            }
        }
        let len = norm(shift);
        if len > limit {
            for c in shift.iter_mut() {
                *c *= limit / len;
            }
        }
        *d = shift;
    });
}

/// Lind et al.'s (2012) correction of a shifted particle's density and velocity: a
/// particle moved by δr_i takes the values the fields have where it now is, to first
/// order, ρ_i += δr_i·∇ρ_i and v_i += (δr_i·∇)v_i. Without it a particle keeps the
/// density and velocity of where it was: shifted across the hydrostatic gradient it
/// carries the wrong pressure, and across a shear it mixes momentum as a viscosity
/// would. The gradients are ∇φ_i = Σ_j V_j (φ_j − φ_i) ∇_iW_ij over fluid neighbours,
/// from the configuration in `view` (the one the shifts came from). Returns, for every
/// real particle, (Δρ, Δv): zero where the shift is.
pub fn taylor_corrections(
    view: &View,
    parts: &Particles,
    kernel: &Wendland,
    shifts: &[[f64; 3]],
    out: &mut Vec<(f64, [f64; 3])>,
) {
    let walk = Walk::new(view, kernel);
    out.clear();
    out.resize(parts.len(), (0.0, [0.0; 3]));
    out.par_iter_mut().enumerate().for_each(|(i, c)| {
        let dr = shifts[i];
        if parts.kind[i] != Kind::Fluid || dr == [0.0; 3] {
            return;
        }
        let vi = view.view_of[i] as usize;
        let (rho_i, v_i) = (
            view.rho[vi] as f64,
            [view.vx[vi] as f64, view.vy[vi] as f64, view.vz[vi] as f64],
        );
        // δr·∇φ = Σ_j V_j (φ_j − φ_i) (δr·r_ij) W'/r
        let (mut drho, mut dv) = (0.0f64, [0.0f64; 3]);
        walk.for_neighbours(view, vi, false, |j, rij, f| {
            let w = f as f64
                * view.vol[j] as f64
                * (dr[0] * rij[0] as f64 + dr[1] * rij[1] as f64 + dr[2] * rij[2] as f64);
            drho += w * (view.rho[j] as f64 - rho_i);
            let v_j = [view.vx[j] as f64, view.vy[j] as f64, view.vz[j] as f64];
            for a in 0..3 {
                dv[a] += w * (v_j[a] - v_i[a]);
            }
        });
        *c = (drho, dv);
    });
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::Tait;
    use crate::ghosts::{Axis, DomainCondition, make_ghosts};

    /// An n×n×n lattice of fluid particles of spacing 1 (x fastest), each with the
    /// density and velocity `field` gives at its position.
    fn lattice(n: usize, field: impl Fn([f64; 3]) -> (f64, [f64; 3])) -> Particles {
        let mut parts = Particles::default();
        for k in 0..n {
            for j in 0..n {
                for i in 0..n {
                    let p = [i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5];
                    let (rho, v) = field(p);
                    let idx = parts.push(p, rho, 1000.0, Kind::Fluid);
                    parts.vel[idx] = v;
                }
            }
        }
        parts
    }

    /// An n×n×n lattice of spacing 1 moving at 1 m/s, periodic along the axes given,
    /// with smoothing length `h`; particle `moved` displaced by `offset`. Returns the
    /// shifts for dt = 0.01 with A = 2.
    fn lattice_shifts(
        n: usize,
        h: f64,
        periodic: &[Axis],
        moved: usize,
        offset: [f64; 3],
    ) -> Vec<[f64; 3]> {
        let kernel = Wendland::new(h);
        let eos = Tait::new(1000.0, 20.0, 7.0);
        let mut parts = lattice(n, |_| (1000.0, [1.0, 0.0, 0.0]));
        for a in 0..3 {
            parts.pos[moved][a] += offset[a];
        }
        let conditions: Vec<DomainCondition> = periodic
            .iter()
            .map(|&axis| DomainCondition::Periodic {
                axis,
                min: 0.0,
                max: n as f64,
            })
            .collect();
        let ghosts = make_ghosts(&conditions, &parts.pos, kernel.support());
        let mut view = View::default();
        view.build(&parts, &ghosts, &eos, kernel.support(), 1)
            .expect("view");
        let mut out = Vec::new();
        let settings = Shifting::for_lattice(2.0, &kernel, 1.0);
        shifts(&view, &ghosts, &parts, &kernel, &settings, 0.01, &mut out);
        out
    }

    #[test]
    fn a_regular_lattice_is_left_alone_and_a_displaced_particle_is_pushed_back() {
        let all = [Axis::X, Axis::Y, Axis::Z];
        let n = 8;
        let still = lattice_shifts(n, 1.3, &all, 0, [0.0; 3]);
        let largest = still.iter().map(|s| norm(*s)).fold(0.0, f64::max);
        assert!(largest < 1e-6, "shift on a perfect lattice: {largest:e}");
        // displace one interior particle by 0.2 dx along x: it is shifted back along −x
        let moved = 4 * n * n + 4 * n + 4;
        let s = lattice_shifts(n, 1.3, &all, moved, [0.2, 0.0, 0.0])[moved];
        assert!(s[0] < 0.0, "shift {s:?} does not point back");
        // (to the f32 sums' rounding, as in the pair loop)
        assert!(
            s[1].abs() < 1e-4 * s[0].abs() && s[2].abs() < 1e-4 * s[0].abs(),
            "shift {s:?} leaves the x axis"
        );
        // and by no more than the guard, 0.1 h
        assert!(norm(s) <= 0.1 * 1.3 + 1e-12);
    }

    #[test]
    fn free_surface_particles_are_not_shifted_and_those_under_them_only_along_it() {
        // periodic in x and y, free at the bottom and top faces; 12 layers, so the
        // kernel's reach (2h ≤ 4 dx) leaves an interior between the two surfaces
        let n = 12;
        for h in [1.3, 2.0] {
            let s = lattice_shifts(n, h, &[Axis::X, Axis::Y], 0, [0.0; 3]);
            for (i, shift) in s.iter().enumerate() {
                let layer = i / (n * n);
                if layer == 0 || layer == n - 1 {
                    assert_eq!(*shift, [0.0; 3], "h {h}: surface particle {i} shifted");
                }
                // the layers under a surface have a concentration gradient towards it
                // on a perfect lattice, and must not follow it
                assert!(
                    norm(*shift) < 1e-6,
                    "h {h}: particle {i} (layer {layer}) shifted by {shift:?}"
                );
            }
            // a particle one layer under the top displaced along the surface is pushed
            // back along it, not up out of its layer
            let moved = (n - 2) * n * n + 5 * n + 5;
            let d = lattice_shifts(n, h, &[Axis::X, Axis::Y], moved, [0.2, 0.0, 0.0])[moved];
            assert!(
                d[0] < 0.0,
                "h {h}: near-surface shift {d:?} does not point back"
            );
            assert!(
                d[2].abs() < 0.1 * d[0].abs(),
                "h {h}: near-surface shift {d:?} leaves the surface's plane"
            );
            // deeper down a displaced particle is shifted in full
            let deep = (n / 2) * n * n + 5 * n + 5;
            let d = lattice_shifts(n, h, &[Axis::X, Axis::Y], deep, [0.0, 0.0, 0.2])[deep];
            assert!(
                d[2] < 0.0,
                "h {h}: interior shift {d:?} does not point back"
            );
        }
    }

    #[test]
    fn the_taylor_correction_gives_a_shifted_particle_the_linear_fields_values() {
        // a 12³ lattice of spacing 1 with ρ = 1000 + 0.5 z and v = (0.1 z, 0, 0.02 x):
        // the centre particle, shifted by δr, takes ρ and v from where it moved to, and
        // one that is not shifted is left alone
        let n = 12;
        let eos = Tait::new(1000.0, 20.0, 7.0);
        let parts = lattice(n, |p| (1000.0 + 0.5 * p[2], [0.1 * p[2], 0.0, 0.02 * p[0]]));
        let centre = (n / 2) * n * n + (n / 2) * n + n / 2;
        let dr = [0.03, -0.02, 0.05];
        let mut shifts = vec![[0.0; 3]; parts.len()];
        shifts[centre] = dr;
        for h in [1.3, 2.0] {
            let kernel = Wendland::new(h);
            let mut view = View::default();
            view.build(&parts, &[], &eos, kernel.support(), 1)
                .expect("view");
            let mut out = Vec::new();
            taylor_corrections(&view, &parts, &kernel, &shifts, &mut out);
            let (drho, dv) = out[centre];
            let (want_rho, want_v) = (0.5 * dr[2], [0.1 * dr[2], 0.0, 0.02 * dr[0]]);
            // the lattice's kernel sums are exact to about 1 % (∇·r = 3 within 5 %)
            assert!(
                (drho - want_rho).abs() < 0.05 * want_rho,
                "h {h}: Δρ {drho}"
            );
            for a in [0, 2] {
                assert!(
                    (dv[a] - want_v[a]).abs() < 0.05 * want_v[a].abs(),
                    "h {h}: Δv {dv:?} against {want_v:?}"
                );
            }
            assert!(dv[1].abs() < 1e-9, "h {h}: Δv_y {}", dv[1]);
            assert_eq!(
                out[centre + 1],
                (0.0, [0.0; 3]),
                "h {h}: unshifted particle"
            );
        }
    }

    #[test]
    fn the_surface_threshold_lies_between_the_lattice_surface_layer_and_the_next() {
        for h in [1.3, 1.5, 2.0, 2.25] {
            let kernel = Wendland::new(h);
            let t = Shifting::for_lattice(2.0, &kernel, 1.0).surface_threshold;
            let [top, next, inside] = [0, 1, 8].map(|l| lattice_divergence(&kernel, 1.0, l));
            assert!(
                top < t && t < next && next < inside,
                "h {h}: {top} < {t} < {next} < {inside}"
            );
            // the full kernel gives ∇·r = 3 to the lattice's summation error
            assert!((inside - 3.0).abs() < 0.05 * 3.0, "h {h}: inside {inside}");
            // and the spacing scales out
            let scaled = Shifting::for_lattice(2.0, &Wendland::new(0.1 * h), 0.1).surface_threshold;
            assert!((scaled - t).abs() < 1e-9, "h {h}: {scaled} against {t}");
        }
    }

    /// The same on a 2-D kernel and square lattice, whose bulk has ∇·r = 2: a 3-D
    /// threshold (between 1.9 and 2.9) would call every 2-D particle free surface.
    #[test]
    fn the_surface_threshold_of_a_two_dimensional_lattice() {
        for h in [1.3, 2.0] {
            let kernel = Wendland::in_dimensions(h, crate::dimensions::Dimensions::Two);
            let t = Shifting::for_lattice(2.0, &kernel, 1.0).surface_threshold;
            let [top, next, inside] = [0, 1, 8].map(|l| lattice_divergence(&kernel, 1.0, l));
            assert!(
                top < t && t < next && next < inside,
                "h {h}: {top} < {t} < {next} < {inside}"
            );
            assert!((inside - 2.0).abs() < 0.05 * 2.0, "h {h}: inside {inside}");
        }
    }
}
