//! `hydroelastic validate ...`: the validations against data no one here wrote, at
//! full resolution (their small versions are in the test suite).

use std::time::Instant;

use anyhow::{Context, Result};

use crate::commands::radiation::Parallel;
use crate::progress::Progress;
use fluid_sph::cases::{
    DamBreak, HydrostaticTank, KOSHIZUKA_OKA, Layout, MARTIN_MOYCE, front_time_lag, interpolate,
};
use fluid_sph::standing_wave::{StandingWave, WaveDecay};
use fluid_sph::{AtRest, Kind, Simulation};

mod decay;
mod heave;
mod tank;
mod wave;

pub use decay::*;
pub use heave::*;
pub use tank::*;
pub use wave::*;

/// How a validation's layout is named in its output.
pub(super) fn layout_name(layout: Layout) -> String {
    match layout {
        Layout::Plane => "native 2-D".into(),
        Layout::Slab { layers } => format!("quasi-2-D periodic slab of {layers} layer(s)"),
        Layout::ThreeD { width, half } => format!(
            "3-D tank {width} m wide{}",
            if half {
                " (half, symmetry plane at y = 0)"
            } else {
                ""
            }
        ),
    }
}

/// "`what` off by +x % (criterion y %)" when the relative error `e` misses `tol` or is NaN.
pub(super) fn missed(what: &str, e: f64, tol: f64) -> Option<String> {
    (e.is_nan() || e.abs() > tol).then(|| {
        format!(
            "{what} off by {:+.1}% (criterion {:.0}%)",
            100.0 * e,
            100.0 * tol
        )
    })
}

#[cfg(test)]
mod tests {
    use super::DecayCheck;
    use coupling::coupled::decay;

    /// (m + A) q̈ + B q̇ + C q = 0 from q = 0, q̇ = v, by the exact solution.
    fn damped(m_a: f64, b: f64, c: f64, v: f64, dt: f64, t_end: f64) -> (Vec<f64>, Vec<f64>) {
        let wn = (c / m_a).sqrt();
        let z = b / (2.0 * (c * m_a).sqrt());
        let wd = wn * (1.0 - z * z).sqrt();
        let n = (t_end / dt) as usize;
        let t: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
        let q = t
            .iter()
            .map(|t| v / wd * (-z * wn * t).exp() * (wd * t).sin())
            .collect();
        (t, q)
    }

    #[test]
    fn a_decay_with_the_forced_runs_coefficients_meets_its_prediction() {
        // the box section with potential flow's a' = 0.825, b' = 0.213 at ω' = 0.8
        // (a' = A/(ρBT), b' = B √(B/2g)/(ρBT))
        let b_prime_scale = (2.0f64 / (2.0 * 9.81)).sqrt();
        let (m, a, b, c) = (2000.0, 1650.0, 0.213 * 2000.0 / b_prime_scale, 19620.0);
        let (t, q) = damped(m + a, b, c, 0.3, 1e-3, 20.0);
        let d = decay(&t, &q, 4.0, 0.05).expect("it oscillates");
        let check = DecayCheck {
            period: d.period,
            log_decrement: d.log_decrement,
            log_decrement_error: d.log_decrement_error,
            peaks: d.peaks,
            mass: m,
            stiffness: 0.0,
            restoring: c,
            omega: 2.0 * std::f64::consts::PI / d.period,
            added_mass: a,
            damping: b,
            damping_spread: 0.1 * b,
        };
        let (et, ed) = check.errors();
        assert!(et.abs() < 1e-3 && ed.abs() < 5e-3, "{et} {ed} {check:?}");
        // the prediction with B ± 10 % brackets it, about ± 10 % (ζ ≈ 0.09)
        let dp = check.predicted().unwrap().1;
        let (low, high) = check.predicted_decrement_range();
        let high = high.unwrap();
        assert!(low < dp && dp < high, "{low} {dp} {high}");
        assert!((high / dp - 1.1).abs() < 0.01 && (low / dp - 0.9).abs() < 0.01);
        assert!(
            check.log_decrement_error.is_some(),
            "a long record has more than three extremes"
        );
        // 30 % more damping in the prediction than in the decay is caught
        let heavier = DecayCheck {
            damping: 1.3 * b,
            ..check.clone()
        };
        assert!(heavier.errors().1 < -0.2, "{:?}", heavier.errors());
        // so is 30 % more added mass (√1.3 in the period)
        let massive = DecayCheck {
            added_mass: 1.3 * a + 0.3 * m,
            ..check
        };
        assert!(massive.errors().0 < -0.1, "{:?}", massive.errors());
        // critical damping predicts no oscillation
        let critical = DecayCheck {
            damping: 2.0 * (c * (m + a)).sqrt(),
            ..check.clone()
        };
        assert!(critical.predicted().is_none());
    }
}
