//! One forced job: its simulation, checkpoints and analysis into coefficients and `windows.csv`.

use super::*;
use coupling::radiation_job::JobSimulation;

/// The force history in `dir`'s `forces.csv`.
pub(super) fn read_force_history(rc: &RadiationCase, dir: &Path) -> Result<ForceHistory> {
    Ok(history_from_table(
        &NumericCsv::read(&dir.join("forces.csv"))?,
        rc,
    )?)
}

/// Runs (or resumes) one job's simulation into `dir` (`coupling::radiation_job`), with
/// a progress display, and writes its phase average's outputs.
pub(super) fn simulate_job(
    rc: &RadiationCase,
    run: &coupling::RadiationRun,
    dir: &Path,
    resume: bool,
    quiet: bool,
) -> Result<Simulated> {
    let job = JobSimulation::new(rc, run, dir, resume, !quiet)?;
    if resume {
        let folder = dir.file_name().unwrap_or(dir.as_os_str()).to_string_lossy();
        crate::runner::say_resumed(&folder, job.simulation());
    }
    if !quiet {
        eprintln!("{}", job.describe());
    }
    let mut progress = crate::runner::progress_for(job.runner(), job.simulation());
    let (simulated, phase_average) = job.run(&mut progress)?;
    if let Some(pa) = &phase_average {
        crate::commands::phase_average::write_outputs(pa, &run.layout, dir)?;
    }
    Ok(simulated)
}

/// Runs (or resumes) one job into its folder under `out` and analyses it (first the
/// frequency's rest run, with `radiation.rest_run`).
pub fn run_job(
    rc: &RadiationCase,
    job: &Job,
    out: &Path,
    resume: bool,
    quiet: bool,
) -> Result<JobReport> {
    let run = rc.run_for(job)?;
    let rest = if rc.spec.rest_run {
        Some(ensure_rest_run(rc, job, out, quiet)?)
    } else {
        None
    };
    // an old result is not left beside a new run's files, should that run stop early
    let result_json = job_dir(out, job).join("result.json");
    if result_json.exists() {
        std::fs::remove_file(&result_json)
            .with_context(|| format!("removing {}", result_json.display()))?;
    }
    let sim = simulate_job(rc, &run, &job_dir(out, job), resume, quiet)?;
    let report = analyse_job(rc, &run, out, sim, rest.as_ref())?;
    if !quiet {
        print_report(&report);
    }
    Ok(report)
}
