//! The record of a finished radiation job and the files it reads back: `result.json`
//! (its coefficients, wave readings, energy budget and what it ran with), the column
//! names of `forces.csv` and `waves.csv`, and the damping a wave probe's reading implies.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::CouplingError;
use crate::energy_budget::EnergyBudget;
use crate::fourier::harmonic_amplitude;
use crate::numeric_csv::NumericCsv;
use crate::radiation::{ForceHistory, Job, JobResult, RadiationRun};
use crate::radiation_case::RadiationCase;
use crate::table::Coefficient;

/// A wave probe's reading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WaveReading {
    /// Distance from the hull face in wavelengths.
    pub wavelengths: f64,
    /// Radiated wave amplitude over motion amplitude, ζ/η; `None` where the gauge found
    /// no free surface over the steady window (a probe beyond the tank's water).
    pub amplitude_ratio: Option<f64>,
    /// For a 2-D section, the damping the radiated energy implies, b = 2 ρ g c_g
    /// (ζ/η)² / ω² per metre with the tank's finite-depth group velocity (waves to both
    /// sides; ρ g² (ζ/η)²/ω³ in deep water).
    pub damping_from_waves: Option<f64>,
}

/// What a job leaves in `result.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JobReport {
    /// The analysis.
    pub result: JobResult,
    /// Wave probes.
    pub waves: Vec<WaveReading>,
    /// Particles.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock seconds of the last invocation.
    pub wall_seconds: f64,
    /// Where the body's work went over the steady window (absent in older results).
    #[serde(default)]
    pub energy: Option<EnergyBudget>,
    /// The rest run whose force history was subtracted (`radiation.rest_run`).
    #[serde(default)]
    pub rest_run: Option<String>,
    /// The revision of the analysis that computed `result`
    /// ([`crate::fourier::ANALYSIS_REVISION`]; 0 in results written before it was
    /// recorded).
    #[serde(default)]
    pub analysis: u32,
    /// The `[fluid]` settings the job ran with, less the backend (absent in results
    /// written before they were recorded): a sweep refuses to collect a job whose
    /// scheme the case has since changed.
    #[serde(default)]
    pub scheme: Option<crate::provenance::SchemeRecord>,
    /// The `[hull]` the job ran with (absent in results written before it was
    /// recorded): a sweep refuses to collect a job whose hull the case has since
    /// changed (its breadth, section or bilge radius, say).
    #[serde(default)]
    pub hull: Option<crate::geometry::BoxHull>,
}

impl JobReport {
    /// The heave-heave coefficient of a heave job (a 2-D section's).
    pub fn heave(&self) -> Result<&Coefficient, CouplingError> {
        self.result
            .coefficients
            .iter()
            .find(|c| c.mode_r == "heave" && c.mode_s == "heave")
            .ok_or_else(|| {
                CouplingError::Analysis("a heave job reports the heave-heave coefficient".into())
            })
    }
}

pub fn wave_readings(
    run: &RadiationRun,
    rc: &RadiationCase,
    dir: &Path,
    probes: &[f64],
) -> Result<Vec<WaveReading>, CouplingError> {
    let (t, e) = read_waves(&dir.join("waves.csv"), probes)?;
    let (t0, t1) = run.steady;
    let omega = run.job.omega;
    let g = rc.scheme.gravity;
    Ok(probes
        .iter()
        .zip(&e)
        .map(|(&d, eta)| {
            // drop samples where the gauge found no surface
            let (tt, ee): (Vec<f64>, Vec<f64>) = t
                .iter()
                .zip(eta)
                .filter(|(_, e)| e.is_finite())
                .map(|(a, b)| (*a, *b))
                .unzip();
            let ratio = harmonic_amplitude(&tt, &ee, omega, t0, t1)
                .map(|a| a / run.job.amplitude)
                .filter(|r| r.is_finite());
            WaveReading {
                wavelengths: d,
                amplitude_ratio: ratio,
                damping_from_waves: ratio.and_then(|r| {
                    rc.spec.section_layers.map(|_| {
                        crate::dispersion::section_wave_damping(
                            r,
                            omega,
                            run.layout.depth,
                            g,
                            rc.density,
                        )
                    })
                }),
            }
        })
        .collect())
}

pub fn job_dir(out: &Path, job: &Job) -> PathBuf {
    out.join(job.folder())
}

/// The force history in a `forces.csv` (time, q, q̇, one force per mode), the forces
/// in the order of the case's modes; a mode without its column is an error naming it.
pub fn history_from_table(
    table: &NumericCsv,
    rc: &RadiationCase,
) -> Result<ForceHistory, CouplingError> {
    Ok(ForceHistory {
        t: table.column("time")?.to_vec(),
        q: table.column("q")?.to_vec(),
        forces: rc
            .modes
            .iter()
            .map(|m| Ok(table.column(&force_column(&m.name))?.to_vec()))
            .collect::<Result<_, CouplingError>>()?,
    })
}

/// The `forces.csv` column of the force projected on mode `name`.
pub fn force_column(name: &str) -> String {
    format!("F_{name}")
}

/// The `waves.csv` column of the probe `distance` wavelengths from the body.
pub fn wave_column(distance: f64) -> String {
    format!("eta_{distance}lambda")
}

/// The columns of `forces.csv`: time, q, q̇ and the force projected on each of the
/// case's modes, in the case's order.
pub fn force_header(rc: &RadiationCase) -> Vec<String> {
    let mut header = vec!["time".to_string(), "q".into(), "qdot".into()];
    header.extend(rc.modes.iter().map(|m| force_column(&m.name)));
    header
}

/// The probes' elevations in `waves.csv`, in the order of `probes` (distances in
/// wavelengths); a probe without its column is an error naming it.
pub fn read_waves(path: &Path, probes: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>), CouplingError> {
    let table = NumericCsv::read(path)?;
    let e = probes
        .iter()
        .map(|&d| Ok(table.column(&wave_column(d))?.to_vec()))
        .collect::<Result<_, CouplingError>>()?;
    Ok((table.column("time")?.to_vec(), e))
}
