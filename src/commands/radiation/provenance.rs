//! A finished job read back, or analysed again, where it ran as the case now lays it
//! out (`coupling::provenance`); a job of another case is refused, naming the key.

use super::*;
use coupling::provenance::{RERUN_HINT, changed_since_run, rest_run_changed};

/// The report of a finished job in `out`, refused where the case no longer lays the job
/// out as it ran ([`changed_since_run`]) or asks otherwise about its rest run
/// ([`rest_run_changed`]): what `run` and a plain sweep read back.
pub(super) fn finished_report(rc: &RadiationCase, job: &Job, out: &Path) -> Result<JobReport> {
    let report = read_report(out, job)?;
    let place = format!("{} in {}", job.folder(), out.display());
    if let Some(change) = changed_since_run(rc, &rc.run_for(job)?, &report, out)? {
        bail!("{place} {change}; {RERUN_HINT}");
    }
    if let Some(change) = rest_run_changed(rc, &report) {
        bail!("{place} {change}");
    }
    Ok(report)
}

/// Analyses a finished job again from its force history with this build's analysis
/// (`sweep --reanalyse`), after checking that the case still lays the job out as it
/// ran ([`changed_since_run`]). Nothing is simulated; a case with `radiation.rest_run`
/// needs the frequency's finished rest run.
pub(super) fn reanalyse_job(rc: &RadiationCase, job: &Job, out: &Path) -> Result<JobReport> {
    let old = read_report(out, job)?;
    let run = rc.run_for(job)?;
    let folder = job.folder();
    if let Some(change) = changed_since_run(rc, &run, &old, out)? {
        bail!("--reanalyse: {folder} {change}; {RERUN_HINT}");
    }
    let rest = if rc.spec.rest_run {
        let dir = out.join(job.rest_folder());
        if !dir.join(REST_DONE).exists() {
            bail!(
                "--reanalyse: {folder} needs its rest run {}, which has not finished \
                 (radiation.rest_run = true)",
                job.rest_folder()
            );
        }
        check_rest_run(rc, job, out).map_err(|e| anyhow::anyhow!("--reanalyse: {folder}: {e}"))?;
        Some(read_force_history(rc, &dir)?)
    } else {
        None
    };
    let sim = Simulated {
        particles: old.particles,
        steps: old.steps,
        wall_seconds: old.wall_seconds,
        scheme: old.scheme,
        hull: old.hull,
    };
    // the phase average's files again from its sums, if the job kept one
    let dir = job_dir(out, job);
    if let Some(spec) = &rc.spec.phase_average
        && dir.join(coupling::phase_average::STATE).exists()
    {
        use coupling::phase_average::PhaseAverage;
        let fresh = PhaseAverage::of_run(spec, &run);
        let pa = PhaseAverage::resume_or(fresh, &dir, true)?;
        crate::commands::phase_average::write_outputs(&pa, &run.layout, &dir)?;
    }
    Ok(analyse_job(rc, &run, out, sim, rest.as_ref())?)
}
