//! Renormalised density gradients for the δ-SPH diffusion of Antuono et al. (2010,
//! Comput. Phys. Commun. 181): ⟨∇ρ⟩_i = L_i Σ_j (ρ_j − ρ_i) ∇_iW_ij V_j with
//! L_i = [Σ_j (x_j − x_i) ⊗ ∇_iW_ij V_j]⁻¹, over fluid neighbours.
//!
//! The renormalisation makes the gradient exact for a linear density field even where
//! the kernel is truncated (the free surface), so the diffusion term built on it,
//! ψ_ij = (ρ_j − ρ_i) + ½(⟨∇ρ⟩_i + ⟨∇ρ⟩_j)·(x_i − x_j), vanishes for any linear field —
//! the hydrostatic one and a gravity wave's dynamic pressure near the surface alike —
//! where Fourtakas et al.'s term removes only the hydrostatic part.
//!
//! Where L_i is ill-conditioned (a particle with few neighbours, spray) the gradient is
//! set to zero, which leaves Molteni's term for that particle.

use rayon::prelude::*;

use crate::cpu::pairs::PairConstants;
use crate::cpu::view::View;
use crate::ghosts::Ghost;
use crate::particles::Kind;

/// Smallest determinant of Σ (x_j − x_i) ⊗ ∇W V (1 for a full kernel on a lattice,
/// about 0.1–0.2 with half the support missing) for which the inverse is used.
const MIN_DETERMINANT: f64 = 0.01;

/// Inverse of a 3×3 matrix by cofactors, `None` when |det| < `min_det`.
fn inverse3(a: &[[f64; 3]; 3], min_det: f64) -> Option<[[f64; 3]; 3]> {
    let c =
        |r0: usize, r1: usize, c0: usize, c1: usize| a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
    let cof = [
        [c(1, 2, 1, 2), -c(1, 2, 0, 2), c(1, 2, 0, 1)],
        [-c(0, 2, 1, 2), c(0, 2, 0, 2), -c(0, 2, 0, 1)],
        [c(0, 1, 1, 2), -c(0, 1, 0, 2), c(0, 1, 0, 1)],
    ];
    let det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
    if det.is_nan() || det.abs() < min_det {
        return None;
    }
    // inverse = adjugate / det, adjugate = cofactor matrix transposed
    let mut inv = [[0.0; 3]; 3];
    for r in 0..3 {
        for k in 0..3 {
            inv[r][k] = cof[k][r] / det;
        }
    }
    Some(inv)
}

/// The renormalised density gradient of every entry of `view` (view order): computed
/// for real fluid particles from their fluid neighbours, copied to their ghosts with the
/// ghosts' sign flips, zero for boundary particles. `n` is the number of real particles.
/// Pair geometry is taken as the pair loop takes it (f32 offsets within cells, the
/// kernel gradient factor of [`PairConstants`]).
pub fn renormalised_gradients(
    view: &View,
    n: usize,
    ghosts: &[Ghost],
    k: &PairConstants,
    out: &mut Vec<[f32; 3]>,
) {
    out.clear();
    out.resize(view.len(), [0.0; 3]);
    out.par_iter_mut().enumerate().for_each(|(i, g)| {
        if view.kind[i] != Kind::Fluid || view.src[i] as usize >= n {
            return;
        }
        let cell = view.cell[i];
        let (ox, oy, oz, cx) = (view.ox[i], view.oy[i], view.oz[i], view.cx[i]);
        let rho_i = view.rho[i];
        // a = Σ (x_j − x_i) ⊗ ∇_iW V = −Σ r ⊗ r F V, b = Σ (ρ_j − ρ_i) r F V
        let mut a = [0.0f32; 6];
        let mut b = [0.0f32; 3];
        for dz in -k.radius..=k.radius {
            for dy in -k.radius..=k.radius {
                let by = oy - dy as f32 * k.cell;
                let bz = oz - dz as f32 * k.cell;
                for j in view.row(cell, dy, dz, false) {
                    let rx = (ox - view.ox[j]) + (cx - view.cx[j]) * k.cell;
                    let ry = by - view.oy[j];
                    let rz = bz - view.oz[j];
                    let r2 = rx * rx + ry * ry + rz * rz;
                    if r2 >= k.support2 {
                        continue;
                    }
                    let w = 1.0 - 0.5 * r2.sqrt() * k.inv_h;
                    let fv = k.gc * w * w * w * view.vol[j];
                    let d = (view.rho[j] - rho_i) * fv;
                    b[0] += d * rx;
                    b[1] += d * ry;
                    b[2] += d * rz;
                    a[0] += rx * rx * fv;
                    a[1] += rx * ry * fv;
                    a[2] += rx * rz * fv;
                    a[3] += ry * ry * fv;
                    a[4] += ry * rz * fv;
                    a[5] += rz * rz * fv;
                }
            }
        }
        // the matrix is symmetric here, so a⁻ᵀ = a⁻¹
        let mut m = [
            [-a[0] as f64, -a[1] as f64, -a[2] as f64],
            [-a[1] as f64, -a[3] as f64, -a[4] as f64],
            [-a[2] as f64, -a[4] as f64, -a[5] as f64],
        ];
        if k.planar {
            // in the x–z plane the y row and column vanish: a unit y diagonal inverts
            // the in-plane block alone (b's y component is zero, and so the gradient's)
            m[1] = [0.0, 1.0, 0.0];
            m[0][1] = 0.0;
            m[2][1] = 0.0;
        }
        if let Some(l) = inverse3(&m, MIN_DETERMINANT) {
            for c in 0..3 {
                g[c] =
                    (l[c][0] * b[0] as f64 + l[c][1] * b[1] as f64 + l[c][2] * b[2] as f64) as f32;
            }
        }
    });
    // ghosts take their particle's gradient, mirrored like a velocity
    for i in 0..view.len() {
        let s = view.src[i] as usize;
        if s < n {
            continue;
        }
        let ghost = &ghosts[s - n];
        let of = view.view_of[ghost.src as usize] as usize;
        let src = out[of];
        out[i] = [
            src[0] * ghost.vel_sign[0] as f32,
            src[1] * ghost.vel_sign[1] as f32,
            src[2] * ghost.vel_sign[2] as f32,
        ];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverts_a_matrix_and_refuses_a_singular_one() {
        let a = [[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0]];
        let inv = inverse3(&a, 1e-12).unwrap();
        for r in 0..3 {
            for c in 0..3 {
                let p: f64 = (0..3).map(|k| a[r][k] * inv[k][c]).sum();
                assert!((p - if r == c { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        let sing = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]];
        assert!(inverse3(&sing, 1e-12).is_none());
    }
}
