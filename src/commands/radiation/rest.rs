//! The rest run of a frequency: the tank with the body at rest, once per frequency, whose forces the forced jobs subtract.

use super::*;
use coupling::provenance::{SchemeRecord, settings_change};

/// Marker written into a rest run's folder once it has run to its end: a [`RestDone`]
/// (a bare duration in folders written before that was recorded).
pub(super) const REST_DONE: &str = "rest.done";

/// What `rest.done` records: the rest run's job and the scheme it ran with, so that a
/// changed case does not subtract another case's rest run.
#[derive(Debug, Serialize, Deserialize)]
pub(super) struct RestDone {
    pub(super) job: Job,
    pub(super) scheme: SchemeRecord,
    #[serde(default)]
    pub(super) hull: Option<coupling::BoxHull>,
}

/// Refuses the finished rest run of `job`'s frequency in `out` where it ran another
/// tank, scheme or hull than the case now gives, naming the key. The mode it was run
/// for does not count: the body is at rest, so one rest run serves every mode at its
/// frequency (a sweep runs it once, for the first of them).
pub(super) fn check_rest_run(rc: &RadiationCase, job: &Job, out: &Path) -> Result<()> {
    let done = out.join(job.rest_folder()).join(REST_DONE);
    let text =
        std::fs::read_to_string(&done).with_context(|| format!("reading {}", done.display()))?;
    if let Ok(mut was) = serde_json::from_str::<RestDone>(&text) {
        let rest = job.at_rest();
        was.job.mode.clone_from(&rest.mode);
        if let Some(change) =
            settings_change(rc, &was.job, &rest, Some(&was.scheme), was.hull.as_ref())?
        {
            bail!(
                "{} in {} {change}; remove that folder to run it again, or give the changed \
                 case another --out",
                job.rest_folder(),
                out.display()
            );
        }
    }
    Ok(())
}

/// The body-at-rest companion run of `job`'s frequency (`radiation.rest_run`): run (or
/// resumed) into `rest-w<omega>` under `out` unless it has finished before, and its
/// force history read back; a finished one that ran another tank or scheme than the
/// case now gives is refused ([`check_rest_run`]).
pub fn ensure_rest_run(
    rc: &RadiationCase,
    job: &Job,
    out: &Path,
    quiet: bool,
) -> Result<ForceHistory> {
    let dir = out.join(job.rest_folder());
    let rest = job.at_rest();
    let done = dir.join(REST_DONE);
    if crate::runner::finished_record::<RestDone>(&done)?.is_some() {
        check_rest_run(rc, job, out)?;
    } else {
        let run = rc.run_for(&rest)?;
        let resume = dir.join(crate::runner::CHECKPOINT).exists();
        if !quiet {
            eprintln!(
                "{}: the body at rest, for the forced runs at ω = {}",
                job.rest_folder(),
                job.omega
            );
        }
        simulate_job(rc, &run, &dir, resume, quiet)?;
        let record = RestDone {
            job: rest,
            scheme: scheme_record(rc),
            hull: Some(rc.hull),
        };
        fluid_sph::files::write_atomic(&done, serde_json::to_string_pretty(&record)?.as_bytes())?;
    }
    read_force_history(rc, &dir)
}
