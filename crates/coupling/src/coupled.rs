//! `[coupled]`: a two-way coupled run, the body moving in response to the fluid
//! through its modal equations (see [`crate::modal`]).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::modal::HarmonicForce;
use crate::{CouplingError, TankDesign};

/// Settings of one integrated mode, `[coupled.modes.<name>]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeSettings {
    /// Released initial value q(0) [0].
    #[serde(default)]
    pub initial_q: f64,
    /// Initial velocity q̇(0) [0].
    #[serde(default)]
    pub initial_qdot: f64,
    /// Structural damping ratio ζ (c = 2 ζ √(k m)) [0].
    #[serde(default)]
    pub damping_ratio: f64,
    /// Hold the mode at q(0) instead of integrating it [false].
    #[serde(default)]
    pub held: bool,
    /// Added-mass estimate for the partitioned scheme's stabilisation [0].
    #[serde(default)]
    pub added_mass_estimate: f64,
    /// A harmonic generalised force.
    #[serde(default)]
    pub forcing: Option<HarmonicForce>,
}

/// `[coupled]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoupledSpec {
    /// The integrated modes, by name; the case's other modes are left out.
    pub modes: BTreeMap<String, ModeSettings>,
    /// Simulated time (s).
    pub duration: f64,
    /// The frequency (rad/s) whose wavelength sizes the tank's wave and damping zones
    /// (e.g. near the expected wet natural frequency).
    pub design_omega: f64,
    /// A quasi-2-D section run (heave only), with this many periodic layers.
    #[serde(default)]
    pub section_layers: Option<usize>,
    /// Mass per metre of a section run (kg/m); required with `section_layers`.
    #[serde(default)]
    pub section_mass: Option<f64>,
    /// Time (s) the body is held at rest at its draft while the fluid settles around
    /// it; the initial conditions are released then [0].
    #[serde(default)]
    pub release_time: f64,
    /// Remove the fluid: the modes oscillate at their dry frequencies (a check).
    #[serde(default)]
    pub vacuum: bool,
    /// ParaView output interval (s).
    #[serde(default)]
    pub vtk_interval: Option<f64>,
    /// Checkpoint interval (s) [duration / 10].
    #[serde(default)]
    pub checkpoint_interval: Option<f64>,
    /// Run the case first with every mode held at rest (into `rest/`), and drive the
    /// structure with the fluid force less that rest run's change since the release:
    /// the tank's own slow transients are taken out of the record
    /// ([`crate::rest_force`]) [false].
    #[serde(default)]
    pub rest_run: bool,
    /// Width (s) of the centred moving average over the rest run's forces before they
    /// are subtracted, so its particle noise is not added to the run
    /// [two periods at design_omega].
    #[serde(default)]
    pub rest_smoothing: Option<f64>,
    /// `[coupled.tank]`.
    pub tank: TankDesign,
}

impl CoupledSpec {
    /// The rest run's smoothing width (s): `rest_smoothing`, or two periods at
    /// `design_omega`.
    pub fn rest_window(&self) -> f64 {
        self.rest_smoothing
            .unwrap_or(4.0 * std::f64::consts::PI / self.design_omega)
    }

    /// The rest run's case: every mode held at q = 0 with no forcing, no rest run of
    /// its own; the tank, the scheme, the hold and the duration unchanged.
    pub fn rest_twin(&self) -> Self {
        let mut twin = self.clone();
        twin.rest_run = false;
        twin.rest_smoothing = None;
        for m in twin.modes.values_mut() {
            *m = ModeSettings {
                held: true,
                added_mass_estimate: m.added_mass_estimate,
                ..ModeSettings::default()
            };
        }
        twin
    }

    /// Checks the settings against the case's mode names.
    pub fn validate(&self, mode_names: &[String]) -> Result<(), CouplingError> {
        if self.modes.is_empty() {
            return Err(CouplingError::invalid(
                "coupled.modes",
                "lists no mode to integrate",
            ));
        }
        for (name, m) in &self.modes {
            if !mode_names.contains(name) {
                return Err(CouplingError::invalid(
                    format!("coupled.modes.{name}"),
                    format!(
                        "is not a mode of this case (modes: {})",
                        mode_names.join(", ")
                    ),
                ));
            }
            for (k, v) in [("initial_q", m.initial_q), ("initial_qdot", m.initial_qdot)] {
                if !v.is_finite() {
                    return Err(CouplingError::invalid(
                        format!("coupled.modes.{name}.{k}"),
                        "must be finite",
                    ));
                }
            }
            if !(m.damping_ratio.is_finite() && m.damping_ratio >= 0.0) {
                return Err(CouplingError::invalid(
                    format!("coupled.modes.{name}.damping_ratio"),
                    format!("must be ≥ 0 (got {})", m.damping_ratio),
                ));
            }
            if let Some(f) = m.forcing
                && !(f.amplitude.is_finite() && f.omega.is_finite() && f.omega > 0.0)
            {
                return Err(CouplingError::invalid(
                    format!("coupled.modes.{name}.forcing"),
                    "needs a finite amplitude and a positive omega",
                ));
            }
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(CouplingError::invalid(
                "coupled.duration",
                format!("must be positive (got {})", self.duration),
            ));
        }
        if !(self.release_time.is_finite()
            && self.release_time >= 0.0
            && self.release_time < self.duration)
        {
            return Err(CouplingError::invalid(
                "coupled.release_time",
                format!(
                    "must be ≥ 0 and before the end of the run (got {})",
                    self.release_time
                ),
            ));
        }
        if !(self.design_omega.is_finite() && self.design_omega > 0.0) {
            return Err(CouplingError::invalid(
                "coupled.design_omega",
                format!("must be positive (got {})", self.design_omega),
            ));
        }
        match (self.section_layers, self.section_mass) {
            (Some(_), None) => {
                return Err(CouplingError::invalid(
                    "coupled.section_mass",
                    "a section run (coupled.section_layers) needs its mass per metre (kg/m)",
                ));
            }
            (Some(n), Some(m)) => {
                if !(1..=16).contains(&n) {
                    return Err(CouplingError::invalid(
                        "coupled.section_layers",
                        format!("must be between 1 and 16 (got {n})"),
                    ));
                }
                if !(m.is_finite() && m > 0.0) {
                    return Err(CouplingError::invalid(
                        "coupled.section_mass",
                        format!("must be positive (got {m})"),
                    ));
                }
                if self.modes.keys().any(|k| k != "heave") {
                    return Err(CouplingError::invalid(
                        "coupled.modes",
                        "a section run integrates heave only",
                    ));
                }
            }
            (None, Some(_)) => {
                return Err(CouplingError::invalid(
                    "coupled.section_mass",
                    "is only for section runs (set coupled.section_layers)",
                ));
            }
            (None, None) => {}
        }
        if let Some(w) = self.rest_smoothing {
            if !self.rest_run {
                return Err(CouplingError::invalid(
                    "coupled.rest_smoothing",
                    "is only for rest runs (set coupled.rest_run = true)",
                ));
            }
            if !(w.is_finite() && w > 0.0) {
                return Err(CouplingError::invalid(
                    "coupled.rest_smoothing",
                    format!("must be positive (got {w})"),
                ));
            }
        }
        if self.rest_run && self.vacuum {
            return Err(CouplingError::invalid(
                "coupled.rest_run",
                "a run in vacuum has no fluid whose transients a rest run would take out",
            ));
        }
        crate::check_intervals(&[
            ("coupled.vtk_interval", self.vtk_interval),
            ("coupled.checkpoint_interval", self.checkpoint_interval),
        ])?;
        Ok(())
    }
}

/// Period and logarithmic decrement of a decaying oscillation and the mean it decays
/// to, from its successive extremes (maxima and minima).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Decay {
    /// Twice the mean time between successive extremes (s).
    pub period: f64,
    /// ln(x_k / x_{k+1}) over one period, x the excursion from the mean.
    pub log_decrement: f64,
    /// Extremes used (maxima and minima together).
    pub peaks: usize,
    /// The mean the oscillation decays to, fitted with the decrement.
    pub mean: f64,
    /// One standard error of the decrement, from the scatter of the extremes about the
    /// fitted line (None with three extremes, which the line fits exactly): a record
    /// whose damping force is small beside the fluid's force noise shows it here.
    #[serde(default)]
    pub log_decrement_error: Option<f64>,
}

/// Analyses a free decay. A provisional mean, over the last `tail` seconds, cuts the
/// record into lobes where q crosses it (with a hysteresis of `floor` × the largest
/// excursion, so noise does not split a lobe); each closed lobe's extreme, refined by a
/// parabola, is kept (not the lobe the record starts in, whose extreme may lie before
/// it), down to the first below `floor` × the first. The lobe still open at the end is
/// kept when q has come back across the mean after its extreme: that is how a heavily
/// damped record ends, its next lobe too small to close it.
/// Successive extremes of a linear damped oscillation about a mean μ obey
/// e_{k+1} − μ = −r (e_k − μ) with r = exp(−δ/2): a least-squares line through the
/// pairs (e_k, e_{k+1}) gives r and μ together, so a record that ends before the
/// motion has died out gives no bias through its tail mean. Needs three extremes; from
/// four on, the residuals of that line give the decrement's standard error
/// (σ_δ = 2 σ_r / r, σ_r the slope's standard error).
pub fn decay(t: &[f64], q: &[f64], tail: f64, floor: f64) -> Option<Decay> {
    let n = t.len();
    if n < 5 || q.len() != n {
        return None;
    }
    let tail_start = t[n - 1] - tail;
    let (s, c) = t
        .iter()
        .zip(q)
        .filter(|(ti, _)| **ti >= tail_start)
        .fold((0.0, 0usize), |(s, c), (_, qi)| (s + qi, c + 1));
    let provisional = if c > 0 { s / c as f64 } else { 0.0 };
    let x: Vec<f64> = q.iter().map(|v| v - provisional).collect();
    let big = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if big == 0.0 {
        return None;
    }
    let band = floor * big;
    // lobes: +1 above +band until below −band, −1 the other way round
    let sign_of = |v: f64| {
        if v > band {
            1
        } else if v < -band {
            -1
        } else {
            0
        }
    };
    let mut state = sign_of(x[0]);
    // a lobe the record starts in is not counted
    let mut counting = state == 0;
    let mut best = 0usize;
    let mut extremes: Vec<(f64, f64)> = Vec::new();
    for i in 1..n {
        let sg = sign_of(x[i]);
        if state != 0 && sg == -state {
            if counting {
                let (ti, xi) = refine(t, &x, best);
                extremes.push((ti, xi + provisional));
            }
            counting = true;
            state = sg;
            best = i;
        } else if state == 0 && sg != 0 {
            state = sg;
            best = i;
        } else if state != 0 && (x[i] - x[best]) * state as f64 > 0.0 {
            best = i;
        }
    }
    if state != 0 && counting && x[best + 1..].iter().any(|v| v * (state as f64) < 0.0) {
        let (ti, xi) = refine(t, &x, best);
        extremes.push((ti, xi + provisional));
    }
    let first = (extremes.first()?.1 - provisional).abs();
    let extremes: Vec<(f64, f64)> = extremes
        .into_iter()
        .take_while(|e| (e.1 - provisional).abs() > floor * first)
        .collect();
    if extremes.len() < 3 {
        return None;
    }
    // least squares e_{k+1} = a e_k + b: r = −a, μ = b / (1 + r)
    let pairs: Vec<(f64, f64)> = extremes.windows(2).map(|w| (w[0].1, w[1].1)).collect();
    let m = pairs.len() as f64;
    let (sx, sy) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), (u, v)| (a + u, b + v));
    let (mx, my) = (sx / m, sy / m);
    let (sxx, sxy) = pairs.iter().fold((0.0, 0.0), |(a, b), (u, v)| {
        (a + (u - mx) * (u - mx), b + (u - mx) * (v - my))
    });
    if sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let r = -slope;
    if r <= 0.0 {
        return None;
    }
    let intercept = my - slope * mx;
    let mean = intercept / (1.0 + r);
    let log_decrement_error = (pairs.len() > 2).then(|| {
        let ssr: f64 = pairs
            .iter()
            .map(|(u, v)| (v - slope * u - intercept).powi(2))
            .sum();
        2.0 * (ssr / (m - 2.0) / sxx).sqrt() / r
    });
    let k = extremes.len() - 1;
    Some(Decay {
        period: 2.0 * (extremes[k].0 - extremes[0].0) / k as f64,
        log_decrement: -2.0 * r.ln(),
        peaks: extremes.len(),
        mean,
        log_decrement_error,
    })
}

/// The extreme (maximum or minimum) near sample `i`, by the vertex of a parabola
/// through it and its neighbours.
fn refine(t: &[f64], x: &[f64], i: usize) -> (f64, f64) {
    if i == 0 || i + 1 >= x.len() {
        return (t[i], x[i]);
    }
    let (a, b, d) = (x[i - 1], x[i], x[i + 1]);
    let den = a - 2.0 * b + d;
    let off = if den.abs() > 0.0 {
        0.5 * (a - d) / den
    } else {
        0.0
    };
    let h = 0.5 * (t[i + 1] - t[i - 1]);
    (t[i] + off * h, b - 0.25 * (a - d) * off)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decay_recovers_period_and_decrement_of_a_damped_oscillation() {
        let (wd, zeta, mean) = (2.3, 0.08, -0.02);
        let wn = wd / (1.0f64 - zeta * zeta).sqrt();
        let t: Vec<f64> = (0..40_000).map(|i| i as f64 * 1e-3).collect();
        let q: Vec<f64> = t
            .iter()
            .map(|&t| mean + 0.1 * (-zeta * wn * t).exp() * (wd * t).cos())
            .collect();
        let d = decay(&t, &q, 5.0, 0.02).unwrap();
        let expect_delta = 2.0 * std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt();
        assert!((d.period / (2.0 * std::f64::consts::PI / wd) - 1.0).abs() < 1e-4);
        assert!(
            (d.log_decrement / expect_delta - 1.0).abs() < 5e-3,
            "{} vs {expect_delta}, {} peaks, mean {}",
            d.log_decrement,
            d.peaks,
            d.mean
        );
        assert!((d.mean - mean).abs() < 1e-3);
        let clean_error = d.log_decrement_error.expect("many extremes");
        assert!(clean_error < 1e-3 * expect_delta, "{d:?}");
        // noise does not add peaks
        let noisy: Vec<f64> = q
            .iter()
            .enumerate()
            .map(|(i, v)| v + 2e-4 * ((i * 7919 % 13) as f64 / 6.0 - 1.0))
            .collect();
        let dn = decay(&t, &noisy, 5.0, 0.05).unwrap();
        assert!((dn.period / d.period - 1.0).abs() < 1e-2, "{dn:?}");
        // a record that ends while the motion is still a third of its start: the tail's
        // mean is off by a few % of the amplitude, the fitted one is not
        let short = 6000;
        let ds = decay(&t[..short], &q[..short], 2.0, 0.05).unwrap();
        assert!(
            (ds.log_decrement / expect_delta - 1.0).abs() < 5e-3 && (ds.mean - mean).abs() < 1e-4,
            "{ds:?} against {expect_delta}"
        );
    }

    /// A lightly damped decay (ζ = 2 %, as the barge's wet 2VB) with a disturbance at
    /// frequencies unrelated to its own that moves its extremes by up to 10 % of the
    /// first excursion: the decrement moves, and its standard error covers that. (A
    /// disturbance near an odd multiple of the decay's frequency keeps its phase at
    /// every extreme and biases the decrement without scatter: no analysis of extremes
    /// sees it.)
    #[test]
    fn the_decrement_s_error_covers_what_a_disturbance_does_to_it() {
        let (wd, zeta) = (3.3, 0.02);
        let delta = 2.0 * std::f64::consts::PI * zeta / (1.0f64 - zeta * zeta).sqrt();
        let wn = wd / (1.0f64 - zeta * zeta).sqrt();
        let t: Vec<f64> = (0..12_000).map(|i| i as f64 * 1e-3).collect();
        let clean = |t: f64| 0.03 * (-zeta * wn * t).exp() * (wd * t).sin();
        let d0 = decay(
            &t,
            &t.iter().map(|&t| clean(t)).collect::<Vec<_>>(),
            3.0,
            0.05,
        )
        .expect("it oscillates");
        for (amplitude, phase) in [
            (3e-3, 0.0),
            (3e-3, 1.3),
            (1.5e-3, 2.1),
            (3e-3, 4.0),
            (3e-3, 5.5),
        ] {
            let q: Vec<f64> = t
                .iter()
                .map(|&t| {
                    clean(t)
                        + amplitude
                            * ((1.73 * wd * t + phase).sin() + (2.41 * wd * t + 2.0 * phase).sin())
                            / 2.0
                })
                .collect();
            let d = decay(&t, &q, 3.0, 0.05).expect("it oscillates");
            let error = d.log_decrement_error.expect("more than three extremes");
            assert!(
                (d.log_decrement - delta).abs() < 3.0 * error,
                "{d:?} against δ = {delta}"
            );
            // and the error is not so wide as to say nothing
            assert!(
                error > 20.0 * d0.log_decrement_error.unwrap() && error < delta,
                "{d:?}"
            );
        }
    }

    /// A decay as damped as the box section's at dx = T/10 (δ = 2.2, successive
    /// extremes a third of each other): the fourth extreme lies under the 5 % floor, and
    /// the third is still counted, though the fourth is too small to close its lobe
    /// (before, such a record gave no decay).
    #[test]
    fn a_heavily_damped_decay_keeps_its_third_extreme() {
        let (wd, delta) = (2.5, 2.2);
        let zeta = delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt();
        let wn = wd / (1.0f64 - zeta * zeta).sqrt();
        let t: Vec<f64> = (0..12_000).map(|i| i as f64 * 1e-3).collect();
        let q: Vec<f64> = t
            .iter()
            .map(|&t| 0.07 * (-zeta * wn * t).exp() * (wd * t).sin())
            .collect();
        let d = decay(&t, &q, 2.0, 0.05).expect("three extremes");
        assert_eq!(d.peaks, 3, "{d:?}");
        assert_eq!(
            d.log_decrement_error, None,
            "three extremes fit the line exactly"
        );
        assert!((d.log_decrement / delta - 1.0).abs() < 1e-2, "{d:?}");
        assert!(
            (d.period / (2.0 * std::f64::consts::PI / wd) - 1.0).abs() < 1e-3,
            "{d:?}"
        );
    }
}
