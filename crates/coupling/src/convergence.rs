//! Observed order of convergence and Richardson extrapolation of a coefficient computed
//! at several particle spacings, f(dx) = f₀ + C dx^p (Roache 1998, *Verification and
//! Validation in Computational Science and Engineering*, ch. 5; the grid convergence
//! index of Roache 1994 and ASME V&V 20-2009).
//!
//! The spacings need not be in a constant ratio. The order p is found by weighted
//! least squares over all samples: for each trial p the fit is linear in (f₀, C), and
//! the p of the smallest weighted residual is kept (searched on a fine grid in
//! [`ORDER_RANGE`]). Each sample's weight is 1/σ², σ its scatter (the spread of the
//! one-period windows of a radiation run), so a noisy coarse run does not decide the
//! order. The uncertainty of the limit is given twice: the fit's own standard error of
//! f₀, and the grid convergence index of the two finest samples,
//! GCI = F_s |f₁ − f₂| / (r^p − 1) with F_s = 1.25 and r = dx₂/dx₁.

use serde::{Deserialize, Serialize};

/// The orders searched: from a tenth (barely converging) to 4.
pub const ORDER_RANGE: (f64, f64) = (0.1, 4.0);

/// The safety factor of the grid convergence index with three or more grids.
pub const GCI_SAFETY: f64 = 1.25;

/// One value at one spacing, with its scatter (one standard deviation; zero for an
/// exact value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Particle spacing.
    pub dx: f64,
    /// The value.
    pub value: f64,
    /// Its scatter.
    pub sigma: f64,
}

/// What the samples say of the limit dx → 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extrapolation {
    /// Observed order p.
    pub order: f64,
    /// The order lies at an end of [`ORDER_RANGE`]: the samples do not fix it (no
    /// convergence seen, or faster than any order the search takes).
    pub order_at_bound: bool,
    /// Extrapolated value f₀.
    pub limit: f64,
    /// Standard error of f₀ from the weighted fit at the observed order.
    pub limit_error: f64,
    /// Grid convergence index of the finest sample, F_s |f₁ − f₂| / (r^p − 1).
    pub gci: f64,
    /// C of f = f₀ + C dx^p.
    pub coefficient: f64,
    /// Weighted residual sum of squares Σ ((f − fit)/σ)², for n − 3 degrees of freedom.
    pub chi2: f64,
}

/// The standard error of the mean of one-period window values stepped by a quarter
/// period (as a radiation run's `windows.csv` holds them): windows that overlap are not
/// independent, so the scatter is taken over every fourth one (windows a period apart,
/// sharing no sample), s/√n; NaN with fewer than two such windows.
pub fn window_standard_error(values: &[f64]) -> f64 {
    let apart: Vec<f64> = values.iter().copied().step_by(4).collect();
    let n = apart.len();
    if n < 2 {
        return f64::NAN;
    }
    let mean = apart.iter().sum::<f64>() / n as f64;
    let var = apart.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    (var / n as f64).sqrt()
}

/// The weighted linear least-squares fit of f = f₀ + C x: (f₀, C, residual, σ(f₀)).
fn linear_fit(x: &[f64], f: &[f64], w: &[f64]) -> Option<(f64, f64, f64, f64)> {
    let (mut s, mut sx, mut sxx, mut sf, mut sxf) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for ((&xi, &fi), &wi) in x.iter().zip(f).zip(w) {
        s += wi;
        sx += wi * xi;
        sxx += wi * xi * xi;
        sf += wi * fi;
        sxf += wi * xi * fi;
    }
    let det = s * sxx - sx * sx;
    if det.is_nan() || det.abs() <= 1e-300 * s * sxx {
        return None;
    }
    let c = (s * sxf - sx * sf) / det;
    let f0 = (sf - c * sx) / s;
    let residual = x
        .iter()
        .zip(f)
        .zip(w)
        .map(|((&xi, &fi), &wi)| wi * (fi - f0 - c * xi).powi(2))
        .sum();
    // the covariance of f₀ with the weights as 1/σ²
    let var_f0 = sxx / det;
    Some((f0, c, residual, var_f0.max(0.0).sqrt()))
}

/// The observed order and the limit of `samples` (at least three distinct spacings);
/// `None` with fewer, or where no order fits. A sample's σ is floored at 1e-6 of the
/// largest |value| so that exact samples weigh equally rather than infinitely.
pub fn extrapolate(samples: &[Sample]) -> Option<Extrapolation> {
    let mut s: Vec<Sample> = samples
        .iter()
        .copied()
        .filter(|p| p.dx > 0.0 && p.value.is_finite() && p.dx.is_finite())
        .collect();
    s.sort_by(|a, b| a.dx.total_cmp(&b.dx));
    s.dedup_by(|a, b| a.dx == b.dx);
    if s.len() < 3 {
        return None;
    }
    let scale = s
        .iter()
        .map(|p| p.value.abs())
        .fold(0.0, f64::max)
        .max(1e-300);
    let w: Vec<f64> = s
        .iter()
        .map(|p| 1.0 / p.sigma.abs().max(1e-6 * scale).powi(2))
        .collect();
    let f: Vec<f64> = s.iter().map(|p| p.value).collect();
    // spacings in units of the finest, so dx^p stays of order one
    let unit = s[0].dx;
    let (lo, hi) = ORDER_RANGE;
    let steps = 3900;
    let mut best: Option<(f64, (f64, f64, f64, f64))> = None;
    for k in 0..=steps {
        let p = lo + (hi - lo) * k as f64 / steps as f64;
        let x: Vec<f64> = s.iter().map(|q| (q.dx / unit).powf(p)).collect();
        if let Some(fit) = linear_fit(&x, &f, &w)
            && best.is_none_or(|(_, b)| fit.2 < b.2)
        {
            best = Some((p, fit));
        }
    }
    let (p, (f0, c, chi2, f0_err)) = best?;
    // the fit's σ(f₀) scaled by the reduced χ² where there are degrees of freedom to
    // estimate the scatter from (the windows' spread may under- or over-state it)
    let dof = s.len() as f64 - 3.0;
    let limit_error = if dof > 0.0 {
        f0_err * (chi2 / dof).sqrt().max(1.0)
    } else {
        f0_err
    };
    let r = s[1].dx / s[0].dx;
    let gci = GCI_SAFETY * (s[0].value - s[1].value).abs() / (r.powf(p) - 1.0);
    let bound = 1e-9 * (hi - lo);
    Some(Extrapolation {
        order: p,
        order_at_bound: p <= lo + bound || p >= hi - bound,
        limit: f0,
        limit_error,
        gci,
        coefficient: c / unit.powf(p),
        chi2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(f0: f64, c: f64, p: f64, dxs: &[f64]) -> Vec<Sample> {
        dxs.iter()
            .map(|&dx| Sample {
                dx,
                value: f0 + c * dx.powf(p),
                sigma: 0.0,
            })
            .collect()
    }

    /// Exact samples of f₀ + C dx^p give back p, f₀ and C, at spacings in no constant
    /// ratio (T/4, T/8, T/12, T/16) and for either sign of C.
    #[test]
    fn recovers_the_order_and_the_limit_of_exact_samples() {
        let dxs = [0.25, 0.125, 1.0 / 12.0, 0.0625];
        for (f0, c, p) in [(0.213, 0.9, 1.0), (0.825, -2.0, 2.0), (1.5, 0.3, 0.5)] {
            let e = extrapolate(&samples(f0, c, p, &dxs)).unwrap();
            assert!((e.order - p).abs() < 2e-3, "p {p}: {e:?}");
            assert!((e.limit - f0).abs() < 1e-3 * f0, "f0 {f0}: {e:?}");
            assert!((e.coefficient - c).abs() < 2e-2 * c.abs(), "C {c}: {e:?}");
            assert!(!e.order_at_bound);
            // the finest sample's error is bracketed by the GCI (F_s > 1)
            let fine = f0 + c * dxs[3].powf(p);
            assert!(e.gci >= (fine - f0).abs(), "{e:?}");
        }
    }

    /// A value that does not change with dx has no order to find: the search ends at a
    /// bound and says so; two samples are too few.
    #[test]
    fn flags_an_order_it_cannot_fix_and_refuses_two_samples() {
        let flat = [0.25, 0.125, 0.0625].map(|dx| Sample {
            dx,
            value: 1.0,
            sigma: 0.01,
        });
        let e = extrapolate(&flat).unwrap();
        assert!(e.order_at_bound, "{e:?}");
        assert!((e.limit - 1.0).abs() < 1e-9 && e.gci == 0.0, "{e:?}");
        let two = &samples(1.0, 1.0, 1.0, &[0.25, 0.125]);
        assert!(extrapolate(two).is_none());
    }

    /// Windows a quarter period apart: every fourth is taken, and the error is their
    /// standard deviation over √n.
    #[test]
    fn the_standard_error_takes_windows_a_period_apart() {
        let values: Vec<f64> = (0..17)
            .map(|i| if (i / 4) % 2 == 0 { 1.0 } else { 3.0 })
            .collect();
        // the windows 0, 4, 8, 12, 16: 1, 3, 1, 3, 1
        let apart = [1.0, 3.0, 1.0, 3.0, 1.0];
        let mean = 1.8;
        let var = apart.iter().map(|v: &f64| (v - mean).powi(2)).sum::<f64>() / 4.0;
        assert!((window_standard_error(&values) - (var / 5.0).sqrt()).abs() < 1e-12);
        assert!(window_standard_error(&values[..4]).is_nan());
    }

    /// Noisy samples are weighed by their σ: a coarse sample far off the line but with
    /// a large σ hardly moves the limit, and the limit's error reflects the scatter.
    #[test]
    fn weighs_samples_by_their_scatter() {
        let mut s = samples(0.2, 0.5, 1.0, &[0.25, 0.125, 1.0 / 12.0, 0.0625]);
        for q in s.iter_mut() {
            q.sigma = 0.002;
        }
        s[0].value += 0.05;
        s[0].sigma = 0.2;
        let e = extrapolate(&s).unwrap();
        assert!((e.limit - 0.2).abs() < 0.01, "{e:?}");
        assert!(e.limit_error > 0.0 && e.limit_error < 0.05, "{e:?}");
    }
}
