//! Forced-oscillation radiation runs (§2.5–2.6): one mode oscillated at one frequency,
//! the fluid force on the body projected onto every mode, the static part removed and
//! the remainder Fourier-analysed into generalised added mass and damping.
//!
//! Index convention (the paper's F_rs): r is the forced (motion) mode, s the mode the
//! force is projected on, so A_rs is the force in mode s per unit acceleration of mode r.

use serde::{Deserialize, Serialize};

use crate::CouplingError;
use crate::dispersion::group_velocity;
use crate::forcing::ForcedMotion;
use crate::fourier::{Estimate, Windows, window_values};
use crate::geometry::{BoxHull, TankDesign, TankLayout};
use crate::table::Coefficient;
use fluid_sph::{SchemeSpec, Setup};
use modes::{DisplacementModel, Mode};

fn d_ramp() -> f64 {
    2.0
}
fn d_transient() -> f64 {
    1.0
}

/// Settings that may differ per frequency (the paper's Table 2 changes the domain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrequencyOverride {
    /// The frequency it applies to (rad/s).
    pub omega: f64,
    /// Motion amplitude q_a.
    #[serde(default)]
    pub amplitude: Option<f64>,
    /// Water depth (m).
    #[serde(default)]
    pub depth: Option<f64>,
    /// Wave zone (m).
    #[serde(default)]
    pub wave_zone: Option<f64>,
    /// Damping zone (m).
    #[serde(default)]
    pub damping_zone: Option<f64>,
    /// Simulated time (s).
    #[serde(default)]
    pub duration: Option<f64>,
    /// Ramp length in periods (overrides `radiation.ramp_periods`).
    #[serde(default)]
    pub ramp_periods: Option<f64>,
    /// Run this frequency in a tank shorter than the wave needs, as the paper's Table 2
    /// does at ω ≤ 0.4 rad/s: the analysis window runs to the end of the run even after
    /// waves reflected from the far walls are back at the hull, and a wave zone under
    /// half a wavelength is allowed. `check` warns instead of refusing, and the
    /// coefficients are marked `past_reflections` [false].
    #[serde(default)]
    pub accept_short_tank: bool,
}

/// `[radiation]`: the sweep of forced-oscillation runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RadiationSpec {
    /// Forced modes, by name ("heave", "pitch", "2VB", ...).
    pub modes: Vec<String>,
    /// Frequencies (rad/s).
    pub frequencies: Vec<f64>,
    /// Motion amplitude q_a (bow displacement with bow normalisation) (m).
    pub amplitude: f64,
    /// Ramp length in periods [2].
    #[serde(default = "d_ramp")]
    pub ramp_periods: f64,
    /// Periods discarded after the ramp before the analysis window [1].
    #[serde(default = "d_transient")]
    pub transient_periods: f64,
    /// Whole periods the body is held at rest before the motion starts, so the fluid
    /// settles around it; the static force is then the mean over the last settling
    /// period [0: the force at t = 0].
    #[serde(default)]
    pub settle_periods: f64,
    /// Also run each frequency's tank with the body held still (`rest-w<omega>`) and
    /// subtract that run's force history from every forced run's at that frequency,
    /// instead of the static force alone: the buoyancy and the tank's own motion after
    /// its hydrostatic start (a slow oscillation of the hull force, a few per cent of
    /// the buoyancy) are the same in both runs and cancel, so no settling is needed
    /// and the analysis window may start early. One extra run per frequency [false].
    #[serde(default)]
    pub rest_run: bool,
    /// Total simulated periods; if absent the run lasts until reflected waves return
    /// (where a frequency accepts a short tank, at least ramp + transient + 4 periods,
    /// since its analysis goes on past them).
    #[serde(default)]
    pub periods: Option<f64>,
    /// Per-frequency settings.
    #[serde(default)]
    pub overrides: Vec<FrequencyOverride>,
    /// Wave probes at these distances from the hull's +x face, in wavelengths [none].
    #[serde(default)]
    pub wave_probes: Vec<f64>,
    /// A 2-D section run: the hull is a box section of breadth B and draft T, halved at
    /// midship; heave only, coefficients per metre of length. It runs in native 2-D
    /// (give 1), or with `fluid.dimensions = 3` as a quasi-2-D slab periodic in y with
    /// this many particle layers.
    #[serde(default)]
    pub section_layers: Option<usize>,
    /// `[radiation.phase_average]`: the flow round a section averaged at fixed phases of
    /// the motion over the steady window, with its vorticity [none].
    #[serde(default)]
    pub phase_average: Option<crate::phase_average::PhaseAverageSpec>,
    /// ParaView output interval (s) [none].
    #[serde(default)]
    pub vtk_interval: Option<f64>,
    /// Checkpoint interval (s of simulated time) [every 5 periods, or a tenth of the run
    /// where that is shorter].
    #[serde(default)]
    pub checkpoint_interval: Option<f64>,
    /// `[radiation.tank]`: the numerical wave tank.
    pub tank: TankDesign,
}

impl RadiationSpec {
    /// Checks the table; `mode_names` are the modes the case defines.
    pub fn validate(&self, mode_names: &[String]) -> Result<(), CouplingError> {
        if self.modes.is_empty() {
            return Err(CouplingError::invalid(
                "radiation.modes",
                "lists no mode to force",
            ));
        }
        if let Some(n) = self.section_layers
            && !(1..=16).contains(&n)
        {
            return Err(CouplingError::invalid(
                "radiation.section_layers",
                format!("must be between 1 and 16 (got {n})"),
            ));
        }
        if let Some(p) = &self.phase_average {
            p.validate(self.section_layers.is_some())?;
        }
        crate::check_intervals(&[
            ("radiation.vtk_interval", self.vtk_interval),
            ("radiation.checkpoint_interval", self.checkpoint_interval),
        ])?;
        for (i, m) in self.modes.iter().enumerate() {
            if !mode_names.contains(m) {
                return Err(CouplingError::invalid(
                    format!("radiation.modes[{i}]"),
                    format!(
                        "`{m}` is not a mode of this case (modes: {})",
                        mode_names.join(", ")
                    ),
                ));
            }
        }
        if self.frequencies.is_empty() {
            return Err(CouplingError::invalid(
                "radiation.frequencies",
                "lists no frequency",
            ));
        }
        for (i, &w) in self.frequencies.iter().enumerate() {
            if !(w.is_finite() && w > 0.0) {
                return Err(CouplingError::invalid(
                    format!("radiation.frequencies[{i}]"),
                    format!("must be positive (got {w})"),
                ));
            }
        }
        if !(self.amplitude.is_finite() && self.amplitude > 0.0) {
            return Err(CouplingError::invalid(
                "radiation.amplitude",
                format!("must be positive (got {})", self.amplitude),
            ));
        }
        if !(self.ramp_periods.is_finite() && self.ramp_periods >= 0.0) {
            return Err(CouplingError::invalid(
                "radiation.ramp_periods",
                format!("must be ≥ 0 (got {})", self.ramp_periods),
            ));
        }
        if !(self.transient_periods.is_finite() && self.transient_periods >= 0.0) {
            return Err(CouplingError::invalid(
                "radiation.transient_periods",
                format!("must be ≥ 0 (got {})", self.transient_periods),
            ));
        }
        if !(self.settle_periods.is_finite()
            && self.settle_periods >= 0.0
            && self.settle_periods.fract() == 0.0)
        {
            return Err(CouplingError::invalid(
                "radiation.settle_periods",
                format!("must be a whole number ≥ 0 (got {})", self.settle_periods),
            ));
        }
        if let Some(p) = self.periods
            && !(p.is_finite() && p > self.ramp_periods + self.transient_periods + 1.0)
        {
            return Err(CouplingError::invalid(
                "radiation.periods",
                format!(
                    "must exceed ramp + transient + 1 period ({}) (got {p})",
                    self.ramp_periods + self.transient_periods + 1.0
                ),
            ));
        }
        for (i, &d) in self.wave_probes.iter().enumerate() {
            if !(d.is_finite() && d >= 0.0) {
                return Err(CouplingError::invalid(
                    format!("radiation.wave_probes[{i}]"),
                    format!("must be ≥ 0 wavelengths (got {d})"),
                ));
            }
        }
        for (i, o) in self.overrides.iter().enumerate() {
            if !self.frequencies.iter().any(|&w| (w - o.omega).abs() < 1e-9) {
                return Err(CouplingError::invalid(
                    format!("radiation.overrides[{i}].omega"),
                    format!("{} is not one of radiation.frequencies", o.omega),
                ));
            }
            for (k, v) in [
                ("amplitude", o.amplitude),
                ("depth", o.depth),
                ("wave_zone", o.wave_zone),
                ("duration", o.duration),
            ] {
                if let Some(v) = v
                    && !(v.is_finite() && v > 0.0)
                {
                    return Err(CouplingError::invalid(
                        format!("radiation.overrides[{i}].{k}"),
                        format!("must be positive (got {v})"),
                    ));
                }
            }
            if let Some(r) = o.ramp_periods
                && !(r.is_finite() && r >= 0.0)
            {
                return Err(CouplingError::invalid(
                    format!("radiation.overrides[{i}].ramp_periods"),
                    format!("must be ≥ 0 (got {r})"),
                ));
            }
        }
        Ok(())
    }

    fn override_for(&self, omega: f64) -> Option<&FrequencyOverride> {
        self.overrides
            .iter()
            .find(|o| (o.omega - omega).abs() < 1e-9)
    }

    /// Every (mode, frequency) job of the sweep.
    pub fn jobs(&self) -> Vec<Job> {
        let mut v = Vec::new();
        for m in &self.modes {
            for &w in &self.frequencies {
                v.push(self.job(m, w));
            }
        }
        v
    }

    /// One job with this frequency's overrides applied.
    pub fn job(&self, mode: &str, omega: f64) -> Job {
        let o = self.override_for(omega);
        let mut design = self.tank.clone();
        if let Some(o) = o {
            if let Some(d) = o.depth {
                design.depth = d;
            }
            if o.wave_zone.is_some() {
                design.wave_zone = o.wave_zone;
            }
            if o.damping_zone.is_some() {
                design.damping_zone = o.damping_zone;
            }
        }
        Job {
            mode: mode.to_string(),
            omega,
            amplitude: o.and_then(|o| o.amplitude).unwrap_or(self.amplitude),
            duration: o.and_then(|o| o.duration),
            periods: self.periods,
            ramp_periods: o.and_then(|o| o.ramp_periods).unwrap_or(self.ramp_periods),
            transient_periods: self.transient_periods,
            settle_periods: self.settle_periods,
            accept_short_tank: o.is_some_and(|o| o.accept_short_tank),
            tank: design,
        }
    }
}

/// One forced-oscillation run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Forced mode.
    pub mode: String,
    /// Frequency (rad/s).
    pub omega: f64,
    /// Amplitude q_a.
    pub amplitude: f64,
    /// Simulated time if fixed (s).
    pub duration: Option<f64>,
    /// Simulated periods if fixed.
    pub periods: Option<f64>,
    /// Ramp (periods).
    pub ramp_periods: f64,
    /// Transient discarded after the ramp (periods).
    pub transient_periods: f64,
    /// Settling at rest before the motion starts (whole periods).
    #[serde(default)]
    pub settle_periods: f64,
    /// Analyse to the end of the run even after reflected waves are back, and allow a
    /// wave zone under half a wavelength ([`FrequencyOverride::accept_short_tank`]).
    #[serde(default)]
    pub accept_short_tank: bool,
    /// The tank for this frequency.
    pub tank: TankDesign,
}

impl Job {
    /// A folder name for the job: `<mode>-w<omega>`.
    pub fn folder(&self) -> String {
        format!("{}-w{:.4}", self.mode, self.omega)
    }

    /// The period 2π/ω.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }

    /// The body-at-rest companion of this job ([`RadiationSpec::rest_run`]): the same
    /// tank, timing and duration with amplitude 0, shared by every mode at this
    /// frequency.
    pub fn at_rest(&self) -> Job {
        Job {
            amplitude: 0.0,
            ..self.clone()
        }
    }

    /// The rest run's folder name: `rest-w<omega>`.
    pub fn rest_folder(&self) -> String {
        format!("rest-w{:.4}", self.omega)
    }
}

/// Everything needed to run and analyse one job.
#[derive(Debug, Clone)]
pub struct RadiationRun {
    /// The job.
    pub job: Job,
    /// The tank.
    pub layout: TankLayout,
    /// The motion.
    pub motion: ForcedMotion,
    /// Names of the projection modes, in force order.
    pub force_modes: Vec<String>,
    /// C_sr for the forced mode r and every s (hydrostatic restoring on the mean
    /// waterplane of the effective hull).
    pub restoring: Vec<f64>,
    /// Simulated time.
    pub duration: f64,
    /// Start and end of the steady window (after ramp and transient, before reflections
    /// unless the job accepts a short tank).
    pub steady: (f64, f64),
    /// Time at which waves reflected from the tank's far walls are back at the hull.
    pub reflection_time: f64,
}

/// A force history: time, the forced coordinate and the whole-body generalised forces.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ForceHistory {
    /// Times.
    pub t: Vec<f64>,
    /// q_r(t).
    pub q: Vec<f64>,
    /// Raw generalised forces F_s(t), one vector per projection mode.
    pub forces: Vec<Vec<f64>>,
}

/// The forced run's history less the body-at-rest run's: every projected force at the
/// forced run's times minus the rest run's, interpolated linearly between its samples
/// (the two runs take different variable time steps). The rest run must cover the
/// forced run's span (to within two of its last steps) and project on as many modes.
pub fn subtract_rest(
    forced: &ForceHistory,
    rest: &ForceHistory,
) -> Result<ForceHistory, CouplingError> {
    if rest.forces.len() != forced.forces.len() {
        return Err(CouplingError::Analysis(format!(
            "the rest run projects on {} modes, the forced run on {}",
            rest.forces.len(),
            forced.forces.len()
        )));
    }
    let (Some(&r0), Some(&r1)) = (rest.t.first(), rest.t.last()) else {
        return Err(CouplingError::Analysis("the rest run has no rows".into()));
    };
    let (f0, f1) = (
        forced.t.first().copied().unwrap_or(0.0),
        forced.t.last().copied().unwrap_or(0.0),
    );
    // the runs end within a time step of each other; the rest run's last value holds
    // over that gap
    let n = rest.t.len();
    let slack = if n > 1 {
        2.0 * (rest.t[n - 1] - rest.t[n - 2])
    } else {
        0.0
    } + 1e-9 * f1.abs().max(1.0);
    if r0 > f0 + slack || r1 < f1 - slack {
        return Err(CouplingError::Analysis(format!(
            "the rest run covers {r0:.3}–{r1:.3} s, short of the forced run's {f0:.3}–{f1:.3} s (run it to the end)"
        )));
    }
    // for each forced time: the rest samples either side and the weight of the later
    let mut k = 0;
    let at: Vec<(usize, usize, f64)> = forced
        .t
        .iter()
        .map(|&t| {
            while k + 2 < n && rest.t[k + 1] < t {
                k += 1;
            }
            let k1 = (k + 1).min(n - 1);
            let (a, b) = (rest.t[k], rest.t[k1]);
            let w = if b > a {
                ((t - a) / (b - a)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (k, k1, w)
        })
        .collect();
    let forces = forced
        .forces
        .iter()
        .zip(&rest.forces)
        .map(|(f, r)| {
            f.iter()
                .zip(&at)
                .map(|(fi, &(k, k1, w))| fi - ((1.0 - w) * r[k] + w * r[k1]))
                .collect()
        })
        .collect();
    Ok(ForceHistory {
        t: forced.t.clone(),
        q: forced.q.clone(),
        forces,
    })
}

/// The analysis of one job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobResult {
    /// The job.
    pub job: Job,
    /// One coefficient row per projection mode.
    pub coefficients: Vec<Coefficient>,
    /// The window analysed.
    pub window: (f64, f64),
    /// Windows averaged.
    pub windows: usize,
    /// Water depth, draft and zones actually used.
    pub depth: f64,
    /// Effective draft.
    pub draft: f64,
    /// Radiated wavelength.
    pub wavelength: f64,
    /// The window reaches past the return of waves reflected from the far walls (a job
    /// that accepts a short tank).
    #[serde(default)]
    pub past_reflections: bool,
}

impl RadiationRun {
    /// Lays out the run of `job` for a box hull with the given modes (the case's
    /// modes, in order; the forced one is found by name).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        job: &Job,
        hull: &BoxHull,
        modes: &[Mode],
        scheme: &SchemeSpec,
        section_layers: Option<usize>,
    ) -> Result<Self, CouplingError> {
        let g = scheme.gravity;
        let layout = match section_layers {
            None => TankLayout::barge(hull, &job.tank, job.omega, g, scheme.dx)?,
            Some(n) => TankLayout::section(
                hull,
                &job.tank,
                job.omega,
                g,
                scheme.dx,
                n,
                scheme.dimensions(),
            )?,
        };
        let r = modes
            .iter()
            .position(|m| m.name == job.mode)
            .ok_or_else(|| {
                CouplingError::invalid("radiation.modes", format!("unknown mode `{}`", job.mode))
            })?;
        let period = job.period();
        // a whole number of periods, so sin ω(t − t_s) = sin ωt in the analysis
        let settle = job.settle_periods.round() * period;
        let ramp = job.ramp_periods * period;
        let start = settle + ramp + job.transient_periods * period;
        let cg = group_velocity(job.omega, layout.depth, g);
        let reflection_time = settle + 2.0 * (layout.wave_zone + layout.damping_zone) / cg;
        let duration = settle
            + match (job.duration, job.periods) {
                (Some(d), _) => d,
                (None, Some(p)) => p * period,
                // past the reflections' return only where the analysis goes on there
                (None, None) if job.accept_short_tank => {
                    (reflection_time - settle).max(start - settle + 4.0 * period)
                }
                (None, None) => reflection_time - settle,
            };
        let end = if job.accept_short_tank {
            duration
        } else {
            duration.min(reflection_time)
        };
        // hydrostatic restoring of the effective waterplane (lengths on the lattice);
        // the section case is per metre of length
        let (_, wp_breadth) = layout.waterplane();
        let (wp_start, wp_end) = layout.waterplane_x();
        let c = modes::restoring_matrix(
            modes,
            modes[r].length,
            scheme.density,
            g,
            &|_| wp_breadth,
            wp_start,
            wp_end,
            &[],
        );
        Ok(Self {
            job: job.clone(),
            motion: ForcedMotion {
                amplitude: job.amplitude,
                omega: job.omega,
                ramp,
                start: settle,
            },
            force_modes: modes.iter().map(|m| m.name.clone()).collect(),
            restoring: (0..modes.len()).map(|s| c[(s, r)]).collect(),
            duration,
            steady: (start, end),
            reflection_time,
            layout,
        })
    }

    /// The solver set-up: the forced mode moves the body, every mode is projected.
    pub fn setup(
        &self,
        scheme: &SchemeSpec,
        modes: &[Mode],
        kinematics: DisplacementModel,
    ) -> Result<Setup, CouplingError> {
        let forced: Vec<Mode> = modes
            .iter()
            .filter(|m| m.name == self.job.mode)
            .cloned()
            .collect();
        self.layout.build(scheme, &forced, modes, kinematics)
    }

    /// Whole-body generalised forces from the simulated part's.
    pub fn whole_body(&self, forces: &[f64]) -> Vec<f64> {
        forces
            .iter()
            .map(|f| f * self.layout.symmetry_factor)
            .collect()
    }

    /// The static force at rest: the mean over the last settling period, or the force
    /// at t = 0 without settling.
    pub fn static_force(&self, t: &[f64], f: &[f64]) -> f64 {
        let t_s = self.motion.start;
        let period = self.job.period();
        if t_s >= period {
            let (sum, n) = t
                .iter()
                .zip(f)
                .filter(|(ti, _)| **ti > t_s - period && **ti <= t_s)
                .fold((0.0, 0usize), |(s, n), (_, fi)| (s + fi, n + 1));
            if n > 0 {
                return sum / n as f64;
            }
        }
        f.first().copied().unwrap_or(0.0)
    }

    /// The radiation force: F_s − F_s,static + C_sr q_r(t), removing the buoyancy at
    /// rest (as the fluid gave it, see [`Self::static_force`]) and the hydrostatic
    /// restoring force.
    pub fn dynamic_forces(&self, history: &ForceHistory) -> Vec<Vec<f64>> {
        history
            .forces
            .iter()
            .zip(&self.restoring)
            .map(|(f, c)| {
                let f0 = self.static_force(&history.t, f);
                f.iter()
                    .zip(&history.q)
                    .map(|(fi, q)| fi - f0 + c * q)
                    .collect()
            })
            .collect()
    }

    /// Fourier analysis over the steady window: the coefficients, and for every force
    /// mode the one-period windows whose mean and spread they are (for judging whether
    /// the windows have settled: a drift, a beat with a tank mode).
    pub fn analyse(
        &self,
        history: &ForceHistory,
    ) -> Result<(JobResult, Vec<(String, Windows)>), CouplingError> {
        let dynamic = self.dynamic_forces(history);
        let (t0, t1) = self.steady;
        let mut rows = Vec::new();
        let mut windows = Vec::new();
        let mut meta: Option<Estimate> = None;
        for (name, f) in self.force_modes.iter().zip(&dynamic) {
            let w = window_values(&history.t, f, self.job.omega, self.job.amplitude, t0, t1);
            let e = w.as_ref().and_then(Windows::estimate).ok_or_else(|| {
                CouplingError::Analysis(format!(
                    "{} at ω = {}: the steady window [{t0:.2}, {t1:.2}] s holds less than one period ({:.2} s) of force history (run longer, or enlarge the tank so reflections return later)",
                    self.job.mode,
                    self.job.omega,
                    self.job.period()
                ))
            })?;
            rows.push(Coefficient {
                mode_r: self.job.mode.clone(),
                mode_s: name.clone(),
                omega: self.job.omega,
                added_mass: e.added_mass,
                damping: e.damping,
                added_mass_spread: e.added_mass_spread,
                damping_spread: e.damping_spread,
                past_reflections: false,
            });
            windows.extend(w.map(|w| (name.clone(), w)));
            meta = Some(e);
        }
        let e = meta.expect("at least one mode");
        let past_reflections = e.interval.1 > self.reflection_time + 1e-9;
        for row in &mut rows {
            row.past_reflections = past_reflections;
        }
        let result = JobResult {
            job: self.job.clone(),
            coefficients: rows,
            window: e.interval,
            windows: e.windows,
            depth: self.layout.depth,
            draft: self.layout.draft,
            wavelength: self.layout.wavelength,
            past_reflections,
        };
        Ok((result, windows))
    }
}
