//! Probes: SPH-interpolated pressure and velocity at points and free-surface elevation
//! along vertical lines, from the fluid particles.
//!
//! Pressure and velocity use the Shepard-normalised interpolant
//! f(x) = Σ f_j W_j V_j / Σ W_j V_j.
//! The free surface at (x, y) is the height where the fluid's kernel sum
//! Σ V_j W(x − x_j) falls to ½ (half the interior value), found by bisection on the
//! vertical line — the usual SPH wave-gauge definition.

use serde::{Deserialize, Serialize};

use crate::eos::Tait;
use crate::ghosts::{DomainCondition, make_ghosts};
use crate::kernel::Wendland;
use crate::particles::{Kind, Particles};

/// A pressure probe at a point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureProbe {
    /// Name in the CSV header.
    pub name: String,
    /// Position (m).
    pub at: [f64; 3],
}

/// A free-surface gauge on the vertical through (x, y).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceGauge {
    /// Name in the CSV header.
    pub name: String,
    /// Horizontal position (x, y) (m).
    pub at: [f64; 2],
    /// Lowest and highest heights searched (m).
    pub z_range: [f64; 2],
}

/// The fluid as probes see it at one instant: real fluid particles and their ghost
/// images (periodic copies, mirror images), with position, volume and pressure.
#[derive(Debug, Clone, Default)]
pub struct FluidSnapshot {
    /// Positions.
    pub pos: Vec<[f64; 3]>,
    /// Volumes m/ρ.
    pub vol: Vec<f64>,
    /// Pressures.
    pub pressure: Vec<f64>,
    /// Velocities (a mirror image's with its normal component reversed).
    pub vel: Vec<[f64; 3]>,
}

impl FluidSnapshot {
    /// Takes the snapshot; `reach` is the kernel support.
    pub fn new(parts: &Particles, conditions: &[DomainCondition], eos: &Tait, reach: f64) -> Self {
        let mut s = Self::default();
        let fluid: Vec<usize> = (0..parts.len())
            .filter(|&i| parts.kind[i] == Kind::Fluid)
            .collect();
        let fpos: Vec<[f64; 3]> = fluid.iter().map(|&i| parts.pos[i]).collect();
        let ghosts = make_ghosts(conditions, &fpos, reach);
        let mut push = |i: usize, p: [f64; 3], sign: [f64; 3]| {
            s.pos.push(p);
            s.vol.push(parts.mass[i] / parts.rho[i]);
            s.pressure.push(eos.pressure(parts.rho[i]));
            let v = parts.vel[i];
            s.vel.push([v[0] * sign[0], v[1] * sign[1], v[2] * sign[2]]);
        };
        for &i in &fluid {
            push(i, parts.pos[i], [1.0; 3]);
        }
        for g in &ghosts {
            push(fluid[g.src as usize], g.pos, g.vel_sign);
        }
        s
    }

    fn near(&self, x: f64, y: f64, z: Option<f64>, reach: f64) -> Vec<usize> {
        (0..self.pos.len())
            .filter(|&i| {
                let p = self.pos[i];
                let dz = z.map_or(0.0, |z| p[2] - z);
                (p[0] - x).powi(2) + (p[1] - y).powi(2) + dz * dz < reach * reach
            })
            .collect()
    }

    /// Shepard-interpolated pressure at a point; `None` where no fluid is within reach.
    pub fn pressure_at(&self, kernel: &Wendland, at: [f64; 3]) -> Option<f64> {
        let (mut num, mut den) = (0.0, 0.0);
        for i in self.near(at[0], at[1], Some(at[2]), kernel.support()) {
            let p = self.pos[i];
            let r =
                ((p[0] - at[0]).powi(2) + (p[1] - at[1]).powi(2) + (p[2] - at[2]).powi(2)).sqrt();
            let wv = kernel.w(r) * self.vol[i];
            num += self.pressure[i] * wv;
            den += wv;
        }
        (den > 0.0).then(|| num / den)
    }

    /// Shepard-interpolated velocities at many points (a grid), each `None` where the
    /// fluid's kernel sum Σ V_j W_j there is under ½, the free-surface gauge's
    /// threshold: above the surface, inside a body, or out of the fluid. The particles
    /// are binned into cells of the kernel support once, so a grid of n points costs
    /// n times the particles of 27 cells.
    pub fn velocities_at(&self, kernel: &Wendland, points: &[[f64; 3]]) -> Vec<Option<[f64; 3]>> {
        let reach = kernel.support();
        let cell = |p: [f64; 3]| p.map(|c| (c / reach).floor() as i64);
        let mut bins: std::collections::HashMap<[i64; 3], Vec<usize>> =
            std::collections::HashMap::new();
        for (i, &p) in self.pos.iter().enumerate() {
            bins.entry(cell(p)).or_default().push(i);
        }
        points
            .iter()
            .map(|&at| {
                let c = cell(at);
                let (mut num, mut den) = ([0.0; 3], 0.0);
                for dx in -1..=1 {
                    for dy in -1..=1 {
                        for dz in -1..=1 {
                            let Some(list) = bins.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                                continue;
                            };
                            for &i in list {
                                let p = self.pos[i];
                                let r = ((p[0] - at[0]).powi(2)
                                    + (p[1] - at[1]).powi(2)
                                    + (p[2] - at[2]).powi(2))
                                .sqrt();
                                if r >= reach {
                                    continue;
                                }
                                let wv = kernel.w(r) * self.vol[i];
                                for k in 0..3 {
                                    num[k] += self.vel[i][k] * wv;
                                }
                                den += wv;
                            }
                        }
                    }
                }
                (den >= 0.5).then(|| num.map(|n| n / den))
            })
            .collect()
    }

    /// Free-surface elevation on the vertical through (x, y), or `None` if the kernel
    /// sum never reaches ½ in the range.
    pub fn surface_elevation(
        &self,
        kernel: &Wendland,
        x: f64,
        y: f64,
        z_range: [f64; 2],
    ) -> Option<f64> {
        let cand = self.near(x, y, None, kernel.support());
        let sum = |z: f64| -> f64 {
            cand.iter()
                .map(|&i| {
                    let p = self.pos[i];
                    let r = ((p[0] - x).powi(2) + (p[1] - y).powi(2) + (p[2] - z).powi(2)).sqrt();
                    kernel.w(r) * self.vol[i]
                })
                .sum()
        };
        // scan down from the top for the first height where the sum reaches ½
        let [lo, hi] = z_range;
        let step = 0.25 * kernel.h;
        let mut z = hi;
        if sum(z) >= 0.5 {
            return None;
        }
        while z > lo {
            let zn = (z - step).max(lo);
            if sum(zn) >= 0.5 {
                let (mut a, mut b) = (zn, z);
                for _ in 0..40 {
                    let m = 0.5 * (a + b);
                    if sum(m) >= 0.5 {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                return Some(0.5 * (a + b));
            }
            z = zn;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block of fluid particles on a lattice of spacing `dx` turning rigidly about
    /// (x_c, z_c) in the x-z plane: the interpolated velocity is the rotation's inside
    /// the block, and nothing outside it.
    #[test]
    fn the_interpolated_velocity_of_a_rigid_rotation() {
        let (dx, spin, centre) = (0.1, 0.7, [1.0, 0.0, 0.5]);
        let mut s = FluidSnapshot::default();
        for i in 0..20 {
            for j in 0..3 {
                for k in 0..10 {
                    let p = [
                        (i as f64 + 0.5) * dx,
                        (j as f64 + 0.5) * dx,
                        (k as f64 + 0.5) * dx,
                    ];
                    s.pos.push(p);
                    s.vol.push(dx * dx * dx);
                    s.pressure.push(0.0);
                    // v = Ω × r with Ω along y: (Ω (z − z_c), 0, −Ω (x − x_c))
                    s.vel
                        .push([spin * (p[2] - centre[2]), 0.0, -spin * (p[0] - centre[0])]);
                }
            }
        }
        let kernel = Wendland::new(1.3 * dx);
        let inside = [[0.8, 0.15, 0.45], [1.23, 0.15, 0.61]];
        let outside = [[0.8, 0.15, 1.5], [3.0, 0.15, 0.5]];
        let v = s.velocities_at(&kernel, &[inside[0], inside[1], outside[0], outside[1]]);
        for (n, at) in inside.iter().enumerate() {
            let got = v[n].expect("inside the block");
            let want = [spin * (at[2] - centre[2]), 0.0, -spin * (at[0] - centre[0])];
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 2e-3,
                    "{at:?}: {got:?} vs {want:?}"
                );
            }
        }
        assert!(v[2].is_none() && v[3].is_none(), "{v:?}");
    }
}
