//! Added mass and damping from a force history by Fourier analysis over windows of
//! one period (the paper's eqs. 20–21, derived again).
//!
//! With the motion q = q_a sin ωt and the radiation force F = −A q̈ − B q̇,
//! F = A ω² q_a sin ωt − B ω q_a cos ωt, so over any window of one period T = 2π/ω
//!
//!   A = 2/(T ω² q_a) ∫ F sin ωt dt,    B = −2/(T ω q_a) ∫ F cos ωt dt.
//!
//! (The paper's eq. 20 omits q_a and its eq. 21 has ω² where ω belongs.) A constant in
//! F integrates to zero over a period, but the hydrostatic restoring force −C q, in
//! phase with sin ωt, would add C/ω² to A: it must be removed before the analysis. A
//! linear drift of F within a window would leak into A; each window is therefore fitted
//! with a constant, a trend and the second harmonic as well (see
//! [`window_coefficients`]).

use serde::{Deserialize, Serialize};

/// f at x by linear interpolation between the samples; `None` outside [t₀, t_last].
fn value_at(t: &[f64], f: &[f64], x: f64) -> Option<f64> {
    let (first, last) = (*t.first()?, *t.last()?);
    if x < first || x > last {
        return None;
    }
    let i = t.partition_point(|&s| s < x).clamp(1, t.len() - 1);
    let w = (x - t[i - 1]) / (t[i] - t[i - 1]);
    Some(f[i - 1] + (f[i] - f[i - 1]) * w)
}

/// ∫ f(t) g(t) dt over [a, b] by the trapezoidal rule on the samples, the window ends
/// interpolated linearly (the samples may be unevenly spaced); NaN if [a, b] is not
/// inside the sampled interval.
fn integrate(t: &[f64], f: &[f64], a: f64, b: f64, g: impl Fn(f64) -> f64) -> f64 {
    let (Some(fa), Some(fb)) = (value_at(t, f, a), value_at(t, f, b)) else {
        return f64::NAN;
    };
    let i0 = t.partition_point(|&x| x <= a);
    let i1 = t.partition_point(|&x| x < b);
    let mut pts: Vec<(f64, f64)> = Vec::with_capacity(i1.saturating_sub(i0) + 2);
    pts.push((a, fa));
    pts.extend((i0..i1).map(|i| (t[i], f[i])));
    pts.push((b, fb));
    pts.windows(2)
        .map(|w| 0.5 * (w[1].0 - w[0].0) * (w[0].1 * g(w[0].0) + w[1].1 * g(w[1].0)))
        .sum()
}

/// The analysis's revision, recorded with every job's result so that results computed
/// by an older analysis can be found and recomputed from their force histories. Raise
/// it with every change that alters the coefficients the same history gives.
/// 0: results written before it was recorded (each window fitted with a constant and a
/// trend only); 1: the second harmonic in each window's fit.
pub const ANALYSIS_REVISION: u32 = 1;

/// The window fit's basis: 1, t − t_c, sin ωt, cos ωt, sin 2ωt, cos 2ωt.
const WINDOW_BASIS: usize = 6;

/// Basis function `j` of the window fit at time `x` ([`WINDOW_BASIS`]).
fn window_basis(j: usize, x: f64, omega: f64, centre: f64) -> f64 {
    match j {
        0 => 1.0,
        1 => x - centre,
        2 => (omega * x).sin(),
        3 => (omega * x).cos(),
        4 => (2.0 * omega * x).sin(),
        _ => (2.0 * omega * x).cos(),
    }
}

/// A and B from the one-period window centred at `centre`.
///
/// The window's force is fitted by least squares with a + d (t − t_c) + s₁ sin ωt +
/// c₁ cos ωt + s₂ sin 2ωt + c₂ cos 2ωt, so a constant and a linear drift (a settling
/// static force, a slow seiche) are removed with it; then A = s₁ / (ω² q_a) and
/// B = −c₁ / (ω q_a). The second harmonic is in the fit because the trend is not
/// orthogonal to it over one period: without it, the 2ω force that a quadratic
/// response gives (the heave force of pitch motion, say) would leak through the trend
/// into A and B by an amount that changes with the window's phase. The normal
/// equations are formed with the same quadrature as the force's projections, so a
/// force made of the basis functions is recovered to round-off on any sampling. For a
/// force without a trend or second harmonic this is the Fourier formula
/// A = 2/(T ω² q_a) ∫ F sin ωt dt, B = −2/(T ω q_a) ∫ F cos ωt dt.
pub fn window_coefficients(
    t: &[f64],
    f: &[f64],
    omega: f64,
    amplitude: f64,
    centre: f64,
) -> (f64, f64) {
    let period = 2.0 * std::f64::consts::PI / omega;
    let (a, b) = (centre - 0.5 * period, centre + 0.5 * period);
    // the window's samples and one either side (its ends are interpolated)
    let lo = t.partition_point(|&x| x < a).saturating_sub(1);
    let hi = (t.partition_point(|&x| x <= b) + 1).min(t.len());
    let (ts, fs) = (&t[lo..hi], &f[lo..hi]);
    let basis = |j: usize, x: f64| window_basis(j, x, omega, centre);
    // project(v, k) = ∫ v g_k dt, linear in the samples of v
    let project = |v: &[f64], k: usize| integrate(ts, v, a, b, |x| basis(k, x));
    let samples: Vec<Vec<f64>> = (0..WINDOW_BASIS)
        .map(|j| ts.iter().map(|&x| basis(j, x)).collect())
        .collect();
    let normal = nalgebra::SMatrix::<f64, WINDOW_BASIS, WINDOW_BASIS>::from_fn(|k, j| {
        project(&samples[j], k)
    });
    let rhs = nalgebra::SVector::<f64, WINDOW_BASIS>::from_fn(|k, _| project(fs, k));
    match normal.lu().solve(&rhs) {
        Some(c) => (
            c[2] / (omega * omega * amplitude),
            -c[3] / (omega * amplitude),
        ),
        None => (f64::NAN, f64::NAN),
    }
}

/// Coefficients over a steady interval: the mean over one-period windows stepped by a
/// quarter period, and the spread (max − min) of the window values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Added mass A.
    pub added_mass: f64,
    /// Damping B.
    pub damping: f64,
    /// max − min of A over the windows.
    pub added_mass_spread: f64,
    /// max − min of B over the windows.
    pub damping_spread: f64,
    /// Number of windows.
    pub windows: usize,
    /// The interval analysed.
    pub interval: (f64, f64),
}

/// A and B of one of the one-period windows that [`estimate`] averages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowValue {
    /// The window's centre (s); it spans one period about it.
    pub centre: f64,
    /// Added mass A from this window.
    pub added_mass: f64,
    /// Damping B from this window.
    pub damping: f64,
}

/// The one-period windows over an interval, stepped by a quarter period, with the
/// span they cover: what [`Windows::estimate`] averages.
#[derive(Debug, Clone, PartialEq)]
pub struct Windows {
    /// Every window whose fit succeeded, in time order.
    pub values: Vec<WindowValue>,
    /// From the first window's start to the last window's end (s).
    pub interval: (f64, f64),
}

impl Windows {
    /// The mean of the window values and their spread (max − min); `None` if no
    /// window's fit succeeded.
    pub fn estimate(&self) -> Option<Estimate> {
        let vals = &self.values;
        if vals.is_empty() {
            return None;
        }
        let mean = |g: fn(&WindowValue) -> f64| vals.iter().map(g).sum::<f64>() / vals.len() as f64;
        let range = |g: fn(&WindowValue) -> f64| {
            let (lo, hi) = vals
                .iter()
                .map(g)
                .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(v), h.max(v)));
            hi - lo
        };
        Some(Estimate {
            added_mass: mean(|v| v.added_mass),
            damping: mean(|v| v.damping),
            added_mass_spread: range(|v| v.added_mass),
            damping_spread: range(|v| v.damping),
            windows: vals.len(),
            interval: self.interval,
        })
    }
}

/// The one-period windows over [t0, t1] (clipped to the samples), stepped by a quarter
/// period from t0, with their A and B ([`window_coefficients`]); windows whose fit
/// fails are left out. `None` if [t0, t1] holds less than one period of samples.
pub fn window_values(
    t: &[f64],
    f: &[f64],
    omega: f64,
    amplitude: f64,
    t0: f64,
    t1: f64,
) -> Option<Windows> {
    let period = 2.0 * std::f64::consts::PI / omega;
    let (t0, t1) = (t0.max(*t.first()?), t1.min(*t.last()?));
    if t1 - t0 < period * (1.0 - 1e-9) {
        return None;
    }
    let step = 0.25 * period;
    let n = ((t1 - t0 - period) / step + 1e-9).floor() as usize + 1;
    let values = (0..n)
        .map(|k| t0 + 0.5 * period + k as f64 * step)
        .map(|centre| {
            let (added_mass, damping) = window_coefficients(t, f, omega, amplitude, centre);
            WindowValue {
                centre,
                added_mass,
                damping,
            }
        })
        .filter(|w| w.added_mass.is_finite() && w.damping.is_finite())
        .collect();
    Some(Windows {
        values,
        interval: (t0, t0 + period + (n - 1) as f64 * step),
    })
}

/// Analyses [t0, t1]: the windows' mean and spread ([`window_values`],
/// [`Windows::estimate`]); `None` if it holds less than one period of samples.
pub fn estimate(
    t: &[f64],
    f: &[f64],
    omega: f64,
    amplitude: f64,
    t0: f64,
    t1: f64,
) -> Option<Estimate> {
    window_values(t, f, omega, amplitude, t0, t1)?.estimate()
}

/// The longest stretch of whole periods from `t0` within [t0, t1], as (t0, end), or
/// `None` where [t0, t1] is shorter than one period (round-off of 1e-9 periods allowed).
/// First harmonics and a forced body's mean power are measured over whole periods: over
/// a part period a constant force (the buoyancy) times the displacement would count.
pub fn whole_periods(t0: f64, t1: f64, period: f64) -> Option<(f64, f64)> {
    let n = ((t1 - t0) / period + 1e-9).floor();
    (n >= 1.0).then_some((t0, t0 + n * period))
}

/// Amplitude of the first harmonic of a signal at ω over [t0, t1] (whole periods are
/// used), e.g. the radiated wave height at a probe.
pub fn harmonic_amplitude(t: &[f64], f: &[f64], omega: f64, t0: f64, t1: f64) -> Option<f64> {
    let period = 2.0 * std::f64::consts::PI / omega;
    let (_, b) = whole_periods(t0, t1.min(*t.last()?), period)?;
    let s = integrate(t, f, t0, b, |x| (omega * x).sin());
    let c = integrate(t, f, t0, b, |x| (omega * x).cos());
    let scale = 2.0 / (b - t0);
    let amp = scale * (s * s + c * c).sqrt();
    amp.is_finite().then_some(amp)
}
