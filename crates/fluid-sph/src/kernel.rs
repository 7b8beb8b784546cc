//! The quintic Wendland kernel (Wendland 1995; the paper's §2.1, as in DualSPHysics):
//! W(q) = α_D (1 − q/2)⁴ (2q + 1), q = r/h ∈ [0, 2], with α_D = 21/(16π h³) in three
//! dimensions and 7/(4π h²) in two, so that it integrates to one over the space.

use crate::dimensions::Dimensions;

/// Kernel constants for one smoothing length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wendland {
    /// Smoothing length h.
    pub h: f64,
    /// Normalisation α_D: 21/(16π h³) in 3-D, 7/(4π h²) in 2-D.
    pub alpha: f64,
    /// The space it is normalised in.
    pub dimensions: Dimensions,
}

impl Wendland {
    /// The 3-D kernel for smoothing length h.
    pub fn new(h: f64) -> Self {
        Self::in_dimensions(h, Dimensions::Three)
    }

    /// The kernel for smoothing length h, normalised in `dimensions`.
    pub fn in_dimensions(h: f64, dimensions: Dimensions) -> Self {
        let pi = std::f64::consts::PI;
        let alpha = match dimensions {
            Dimensions::Two => 7.0 / (4.0 * pi * h * h),
            Dimensions::Three => 21.0 / (16.0 * pi * h * h * h),
        };
        Self {
            h,
            alpha,
            dimensions,
        }
    }

    /// Support radius 2h.
    pub fn support(&self) -> f64 {
        2.0 * self.h
    }

    /// W(r).
    pub fn w(&self, r: f64) -> f64 {
        let q = r / self.h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        self.alpha * t * t * t * t * (2.0 * q + 1.0)
    }

    /// (1/r) dW/dr = −5 α_D (1 − q/2)³ / h², so that ∇_i W_ij = (x_i − x_j) · this.
    ///
    /// dW/dq = −5q(1 − q/2)³ α_D; dividing by r = qh removes the 1/r singularity, so
    /// the pair loop needs no division and the self-pair contributes nothing
    /// (its r vector is zero).
    pub fn gradient_factor(&self, r: f64) -> f64 {
        let q = r / self.h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        -5.0 * self.alpha * t * t * t / (self.h * self.h)
    }

    /// W and −h² (1/r) dW/dr at q = r/h < 2, for loops that already hold offsets in
    /// units of h (mDBC's ghost-node sums): no division and no support test, which the
    /// caller has made on q² itself.
    #[inline]
    pub fn w_and_scaled_gradient(&self, q: f64) -> (f64, f64) {
        let t = 1.0 - 0.5 * q;
        let t3 = t * t * t;
        (self.alpha * t3 * t * (2.0 * q + 1.0), 5.0 * self.alpha * t3)
    }

    /// The constant c in gradient_factor = c (1 − q/2)³, as f32 for the pair loops.
    pub fn gradient_constant(&self) -> f32 {
        (-5.0 * self.alpha / (self.h * self.h)) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn normalised_in_three_dimensions() {
        // ∫ W dV = ∫_0^{2h} 4π r² W(r) dr = 1
        let k = Wendland::new(0.7);
        let n = 20000;
        let dr = 2.0 * k.h / n as f64;
        let s: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                4.0 * std::f64::consts::PI * r * r * k.w(r) * dr
            })
            .sum();
        assert_relative_eq!(s, 1.0, max_relative = 1e-7);
    }

    #[test]
    fn normalised_in_two_dimensions() {
        // ∫ W dA = ∫_0^{2h} 2π r W(r) dr = 1
        let k = Wendland::in_dimensions(0.7, Dimensions::Two);
        let n = 20000;
        let dr = 2.0 * k.h / n as f64;
        let s: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                2.0 * std::f64::consts::PI * r * k.w(r) * dr
            })
            .sum();
        assert_relative_eq!(s, 1.0, max_relative = 1e-7);
    }

    /// On a square lattice of spacing dx the 2-D kernel's particle sum Σ_j dx² W_ij is
    /// one, and the gradient's first moment −Σ_j dx² (x_i − x_j) ⊗ ∇_iW_ij the 2×2
    /// identity, to the lattice's quadrature error: 1.0 % and 2.6 % at h = 1.3 dx, 0.12 %
    /// and 0.08 % at h = 2 dx (a property of the kernel on this lattice, as the 3-D
    /// sum's 0.95 % at 1.3 dx in `tests/pair_terms.rs`). The 3-D normalisation, 3/(4h)
    /// times the 2-D one, fails both by far.
    #[test]
    fn lattice_sums_in_two_dimensions() {
        for (h_over_dx, tol) in [(1.3, 3e-2), (2.0, 2e-3)] {
            let dx = 0.1;
            let k = Wendland::in_dimensions(h_over_dx * dx, Dimensions::Two);
            let reach = (k.support() / dx).ceil() as i64;
            let (mut sum, mut m) = (0.0, [[0.0f64; 2]; 2]);
            for a in -reach..=reach {
                for b in -reach..=reach {
                    let r = [a as f64 * dx, b as f64 * dx];
                    let d = r[0].hypot(r[1]);
                    sum += dx * dx * k.w(d);
                    let f = k.gradient_factor(d);
                    for p in 0..2 {
                        for q in 0..2 {
                            m[p][q] -= dx * dx * r[p] * r[q] * f;
                        }
                    }
                }
            }
            assert!(
                (sum - 1.0).abs() < tol,
                "h = {h_over_dx} dx: Σ dx² W = {sum}"
            );
            for p in 0..2 {
                for q in 0..2 {
                    let want = if p == q { 1.0 } else { 0.0 };
                    assert!(
                        (m[p][q] - want).abs() < tol,
                        "h = {h_over_dx} dx: moment {m:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn gradient_factor_is_the_derivative_over_r() {
        let k = Wendland::new(1.3);
        for r in [0.1, 0.5, 1.0, 1.7, 2.5] {
            let d = 1e-6;
            let dwdr = (k.w(r + d) - k.w(r - d)) / (2.0 * d);
            assert_relative_eq!(k.gradient_factor(r) * r, dwdr, max_relative = 1e-6);
        }
        assert_eq!(k.gradient_factor(2.6), 0.0);
        assert_eq!(k.w(2.6), 0.0);
    }

    #[test]
    fn scaled_forms_agree_with_w_and_the_gradient_factor() {
        let k = Wendland::new(1.3);
        for r in [0.0, 0.1, 0.5, 1.0, 1.7, 2.5] {
            let (w, f) = k.w_and_scaled_gradient(r / k.h);
            assert_relative_eq!(w, k.w(r), max_relative = 1e-12);
            assert_relative_eq!(f, -k.gradient_factor(r) * k.h * k.h, max_relative = 1e-12);
        }
    }
}
