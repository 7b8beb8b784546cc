//! The consistency of a case as `check` lists it and `sweep` and `run` refuse it: the
//! machine's memory, and the jobs' own problems from `coupling::consistency`.

use super::*;
use coupling::consistency::draft_problem;

/// What makes one job of a case inconsistent (the problems `check` lists, and `sweep`
/// and `run` refuse), and what it is warned of: the machine's memory first, then the
/// job's own problems (`coupling::consistency`).
pub(super) fn job_consistency(
    rc: &RadiationCase,
    job: &Job,
    run: &RadiationRun,
) -> (Vec<String>, Vec<String>) {
    let (nf, nw, nb) = run.layout.particle_counts();
    let memory = crate::case::memory_problem((nf + nw + nb) as f64, rc.force_memory)
        .map(|why| format!("{}: {why}", job.folder()));
    let (problems, warnings) = coupling::consistency::job_consistency(rc, job, run);
    (memory.into_iter().chain(problems).collect(), warnings)
}

/// Refuses a case `check` would call inconsistent, before `sweep` or `run` simulates
/// anything: the jobs' problems (all of them, or the one job `only` names) and a
/// reference table that does not belong to the case.
pub fn refuse_inconsistent(case: &Case, only: Option<(&str, f64)>) -> Result<()> {
    let rc = coupling::radiation_case::from_case(case)?;
    let mut problems: Vec<String> = draft_problem(&rc).into_iter().collect();
    for job in rc.jobs() {
        if only.is_some_and(|(m, w)| m != job.mode || (w - job.omega).abs() > 1e-9) {
            continue;
        }
        problems.extend(job_consistency(&rc, &job, &rc.run_for(&job)?).0);
    }
    if let Some(r) = &case.reference
        && let Err(e) = r.load(case, &wamit_modes_of(&rc), rc.density, &job_depths(&rc))
    {
        problems.push(format!("{e:#}"));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        bail!(
            "the case is inconsistent (`hydroelastic check` prints its jobs):\n  {}",
            problems.join("\n  ")
        )
    }
}
