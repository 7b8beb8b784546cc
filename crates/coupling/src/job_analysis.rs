//! The analysis of a simulated radiation job from the files in its folder: the force
//! history (less a rest run's), the windowed Fourier analysis into A_rs and B_rs and
//! `windows.csv`, the wave probes' readings, the energy budget, and `result.json`.

use std::path::Path;

use crate::CouplingError;
use crate::energy_budget::energy_budget;
use crate::fourier::ANALYSIS_REVISION;
use crate::geometry::BoxHull;
use crate::job_record::{JobReport, force_column, history_from_table, job_dir, wave_readings};
use crate::numeric_csv::NumericCsv;
use crate::provenance::{SchemeRecord, record_error};
use crate::radiation::{ForceHistory, Job, RadiationRun};
use crate::radiation_case::RadiationCase;

/// What a job's simulation reports to its analysis.
pub struct Simulated {
    /// Particles.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock seconds of the last invocation.
    pub wall_seconds: f64,
    /// [`scheme_record`] of the settings it ran with.
    pub scheme: Option<SchemeRecord>,
    /// The hull it ran with.
    pub hull: Option<BoxHull>,
}

/// The scheme a job runs with as `result.json` records it
/// ([`crate::provenance::SchemeRecord`]).
pub fn scheme_record(rc: &RadiationCase) -> SchemeRecord {
    SchemeRecord::of(&rc.scheme)
}

/// Analyses a simulated job from the files in its folder (`forces.csv`, `energy.csv`,
/// `waves.csv`), less the rest run's force history where given, and writes
/// `result.json`.
pub fn analyse_job(
    rc: &RadiationCase,
    run: &RadiationRun,
    out: &Path,
    sim: Simulated,
    rest: Option<&ForceHistory>,
) -> Result<JobReport, CouplingError> {
    let job = &run.job;
    let dir = job_dir(out, job);
    let names: Vec<String> = rc.modes.iter().map(|m| m.name.clone()).collect();
    let probes: Vec<f64> = rc.spec.wave_probes.clone();
    let force_table = NumericCsv::read(&dir.join("forces.csv"))?;
    let mut history = history_from_table(&force_table, rc)?;
    if let Some(rest) = rest {
        history = crate::radiation::subtract_rest(&history, rest).map_err(|e| {
            CouplingError::Analysis(format!(
                "{}: subtracting {}: {e}",
                job.folder(),
                job.rest_folder()
            ))
        })?;
    }
    let (result, windows) = run.analyse(&history)?;
    write_windows(&dir.join("windows.csv"), job, &windows)?;
    let waves = if probes.is_empty() {
        Vec::new()
    } else {
        wave_readings(run, rc, &dir, &probes)?
    };
    if !names.contains(&job.mode) {
        return Err(CouplingError::Analysis(format!(
            "the forced mode {} is not among the case's modes",
            job.mode
        )));
    }
    // every run writes energy.csv; jobs from before it was written have none
    let energy = if dir.join("energy.csv").exists() {
        let rest_dir = rest.map(|_| out.join(job.rest_folder()));
        Some(energy_budget(
            run,
            &dir,
            &force_table,
            &force_column(&job.mode),
            rest_dir.as_deref(),
        )?)
    } else {
        None
    };
    let report = JobReport {
        result,
        waves,
        particles: sim.particles,
        steps: sim.steps,
        wall_seconds: sim.wall_seconds,
        energy,
        rest_run: rest.is_some().then(|| job.rest_folder()),
        analysis: ANALYSIS_REVISION,
        scheme: sim.scheme,
        hull: sim.hull,
    };
    fluid_sph::files::write_atomic(
        &dir.join("result.json"),
        serde_json::to_string_pretty(&report)
            .map_err(record_error)?
            .as_bytes(),
    )?;
    Ok(report)
}

/// A row of `windows.csv`.
#[derive(serde::Serialize)]
struct WindowRow<'a> {
    mode_r: &'a str,
    mode_s: &'a str,
    omega: f64,
    window_start: f64,
    window_end: f64,
    added_mass: f64,
    damping: f64,
}

/// `windows.csv`: every one-period window's A and B for each force mode (the values
/// whose mean and spread `coefficients.csv` gives), one row per window.
pub fn write_windows(
    path: &Path,
    job: &Job,
    windows: &[(String, crate::fourier::Windows)],
) -> Result<(), CouplingError> {
    let failed = |e: csv::Error| CouplingError::Io(format!("writing {}: {e}", path.display()));
    let mut w = csv::Writer::from_path(path).map_err(failed)?;
    let half = 0.5 * job.period();
    for (mode_s, modes_windows) in windows {
        for v in &modes_windows.values {
            w.serialize(WindowRow {
                mode_r: &job.mode,
                mode_s,
                omega: job.omega,
                window_start: v.centre - half,
                window_end: v.centre + half,
                added_mass: v.added_mass,
                damping: v.damping,
            })
            .map_err(failed)?;
        }
    }
    w.flush()
        .map_err(|e| CouplingError::Io(format!("writing {}: {e}", path.display())))?;
    Ok(())
}

/// The report in a finished job's `result.json`.
pub fn read_report(out: &Path, job: &Job) -> Result<JobReport, CouplingError> {
    let p = job_dir(out, job).join("result.json");
    let text = std::fs::read_to_string(&p)
        .map_err(|e| CouplingError::Io(format!("reading {}: {e}", p.display())))?;
    serde_json::from_str(&text)
        .map_err(|e| CouplingError::Io(format!("parsing {}: {e}", p.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::job_record::force_header;
    use crate::radiation_case::test_cases::rectangle;

    /// A force history made from known coefficients, F = F₀ − C q − A q̈ − B q̇ on the
    /// job's own forced motion, written as a run writes `forces.csv`, analyses back to
    /// A and B, writes `windows.csv` and a `result.json` that reads back as the report.
    #[test]
    fn a_synthetic_force_history_analyses_to_its_coefficients() {
        let rc = rectangle(0.25, 0.1, &[]);
        let job = rc.jobs().remove(0);
        let run = rc.run_for(&job).expect("the job lays out");
        let out =
            std::env::temp_dir().join(format!("coupling-job-analysis-{}", std::process::id()));
        let dir = job_dir(&out, &job);
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b, f0) = (1650.0, 1700.0, 19_620.0);
        let c = run.restoring[0];
        let m = run.motion;
        let dt = job.period() / 400.0;
        let mut text = force_header(&rc).join(",") + "\n";
        let mut t = 0.0;
        while t <= run.duration {
            let (q, qdot) = m.at(t);
            // q̈ by central differences of the exact q̇
            let qddot = (m.at(t + 1e-6).1 - m.at(t - 1e-6).1) / 2e-6;
            let f = f0 - c * q - a * qddot - b * qdot;
            text.push_str(&format!("{t:.10e},{q:.10e},{qdot:.10e},{f:.10e}\n"));
            t += dt;
        }
        std::fs::write(dir.join("forces.csv"), text).unwrap();
        let simulated = Simulated {
            particles: 1,
            steps: 1,
            wall_seconds: 1.0,
            scheme: Some(scheme_record(&rc)),
            hull: Some(rc.hull),
        };
        let report = analyse_job(&rc, &run, &out, simulated, None).expect("it analyses");
        let heave = report.heave().unwrap();
        assert!((heave.added_mass / a - 1.0).abs() < 2e-3, "{heave:?}");
        assert!((heave.damping / b - 1.0).abs() < 2e-3, "{heave:?}");
        assert!(dir.join("windows.csv").exists());
        assert_eq!(read_report(&out, &job).unwrap(), report);
        assert!(report.energy.is_none(), "no energy.csv, no budget");
        std::fs::remove_dir_all(&out).unwrap();
    }
}
