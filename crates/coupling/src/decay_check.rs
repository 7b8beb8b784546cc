//! A free decay of one mode against what forced runs of that mode predict for it: the
//! wet period 2π √((m + A)/(k + C)) and the logarithmic decrement of
//! (m + A) q̈ + B q̇ + (k + C) q = 0 with A and B at the decay's own frequency, and the
//! criteria a validation judges them by.

/// What a free decay of one mode measured and what this project's own forced run of
/// that mode at the measured frequency predicts for it (whole body, or per metre of a
/// section).
#[derive(Debug, Clone, PartialEq)]
pub struct DecayCheck {
    /// Period of the free decay (s).
    pub period: f64,
    /// Logarithmic decrement of the free decay.
    pub log_decrement: f64,
    /// Its standard error (None from three extremes).
    pub log_decrement_error: Option<f64>,
    /// Extremes the decay analysis used.
    pub peaks: usize,
    /// Generalised (structural) mass m_r.
    pub mass: f64,
    /// Generalised structural stiffness k_r (0 for a rigid mode).
    pub stiffness: f64,
    /// Hydrostatic restoring C_rr of the lattice waterplane, as the forced run removes it.
    pub restoring: f64,
    /// Frequency of the forced run, 2π / period (rad/s).
    pub omega: f64,
    /// A_rr of that run.
    pub added_mass: f64,
    /// B_rr of that run.
    pub damping: f64,
    /// The spread of B_rr across that run's analysis windows.
    pub damping_spread: f64,
}

impl DecayCheck {
    /// Undamped wet natural period 2π √((m + A)/(k + C)): the fluid adds its inertia
    /// and its hydrostatic restoring to the structure's.
    pub fn natural_period(&self) -> f64 {
        2.0 * std::f64::consts::PI
            * ((self.mass + self.added_mass) / (self.stiffness + self.restoring)).sqrt()
    }

    /// Damping ratio ζ = B / (2 √((k + C)(m + A))).
    pub fn damping_ratio(&self) -> f64 {
        self.damping
            / (2.0 * ((self.stiffness + self.restoring) * (self.mass + self.added_mass)).sqrt())
    }

    /// The damped period and logarithmic decrement of (m + A) q̈ + B q̇ + (k + C) q = 0:
    /// T_n / √(1 − ζ²) and 2π ζ / √(1 − ζ²); None when ζ ≥ 1 (no oscillation).
    pub fn predicted(&self) -> Option<(f64, f64)> {
        let z = self.damping_ratio();
        if z.is_nan() || z >= 1.0 {
            return None;
        }
        let s = (1.0 - z * z).sqrt();
        Some((
            self.natural_period() / s,
            2.0 * std::f64::consts::PI * z / s,
        ))
    }

    /// The predicted decrement with B at the ends of its window spread, B ± spread
    /// (B clamped at 0; None where the upper end predicts no oscillation).
    pub fn predicted_decrement_range(&self) -> (f64, Option<f64>) {
        let at = |damping: f64| {
            DecayCheck {
                damping,
                ..self.clone()
            }
            .predicted()
            .map(|p| p.1)
        };
        (
            at((self.damping - self.damping_spread).max(0.0)).unwrap_or(f64::NAN),
            at(self.damping + self.damping_spread),
        )
    }

    /// Relative errors of the measured period and decrement against the prediction.
    pub fn errors(&self) -> (f64, f64) {
        match self.predicted() {
            Some((tp, dp)) => (self.period / tp - 1.0, self.log_decrement / dp - 1.0),
            None => (f64::NAN, f64::NAN),
        }
    }
}

/// Criteria of a decay against its forced run (issue 6).
pub struct DecayCriteria {
    /// Relative tolerance on the period.
    pub period: f64,
    /// Relative tolerance on the logarithmic decrement; None: printed, not judged.
    pub log_decrement: Option<f64>,
}

/// "`what` off by +x % (criterion y %)" when the relative error `e` misses `tol` or is NaN.
pub fn missed(what: &str, e: f64, tol: f64) -> Option<String> {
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
    use crate::coupled::decay;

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
