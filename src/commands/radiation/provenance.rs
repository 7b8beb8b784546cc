//! What a finished job ran with, against what the case now asks for: a job of another case is refused, naming the key.

use super::*;

/// The first key (with its old and new values) in which a finished run's job, or the
/// `[fluid]` settings or `[hull]` it recorded (none in folders from before they were),
/// differ from what the case now gives for `job`; the job is compared first, then the
/// scheme, then the hull.
pub(super) fn settings_change(
    rc: &RadiationCase,
    was_job: &Job,
    job: &Job,
    was_scheme: Option<&serde_json::Value>,
    was_hull: Option<&serde_json::Value>,
) -> Result<Option<(String, String, String)>> {
    if let Some(change) = first_difference(
        &serde_json::to_value(was_job)?,
        &serde_json::to_value(job)?,
        "",
    ) {
        return Ok(Some(change));
    }
    if let Some(then) = was_scheme
        && let Some(change) = first_difference(then, &scheme_record(rc)?, "fluid")
    {
        return Ok(Some(change));
    }
    Ok(match was_hull {
        Some(then) => first_difference(then, &hull_record(rc)?, "hull"),
        None => None,
    })
}

/// The first key (dotted path) at which two JSON values differ, with both values.
pub(super) fn first_difference(
    a: &serde_json::Value,
    b: &serde_json::Value,
    path: &str,
) -> Option<(String, String, String)> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let key = |k: &str| {
                if path.is_empty() {
                    k.to_string()
                } else {
                    format!("{path}.{k}")
                }
            };
            x.iter()
                .find_map(|(k, v)| match y.get(k) {
                    Some(w) => first_difference(v, w, &key(k)),
                    None => Some((key(k), v.to_string(), "nothing".into())),
                })
                .or_else(|| {
                    y.iter()
                        .find(|(k, _)| !x.contains_key(*k))
                        .map(|(k, w)| (key(k), "nothing".into(), w.to_string()))
                })
        }
        _ if a != b => Some((path.to_string(), a.to_string(), b.to_string())),
        _ => None,
    }
}

/// How the finished job in `out` ran otherwise than the case now lays it out, as a
/// phrase naming the first key that differs ("ran with tank.depth = 5.0 where the case
/// now gives 6.0"): its motion and tank, depth, draft and wavelength, the force columns
/// of its `forces.csv` and, where `result.json` records it, its scheme; `None` if it is
/// the same job.
pub(super) fn changed_since_run(
    rc: &RadiationCase,
    run: &RadiationRun,
    old: &JobReport,
    out: &Path,
) -> Result<Option<String>> {
    let was = &old.result;
    if let Some((key, then, now)) = settings_change(
        rc,
        &was.job,
        &run.job,
        old.scheme.as_ref(),
        old.hull.as_ref(),
    )? {
        return Ok(Some(format!(
            "ran with {key} = {then} where the case now gives {now}"
        )));
    }
    let new_layout = [run.layout.depth, run.layout.draft, run.layout.wavelength];
    for ((name, then), now) in ["water depth", "draft", "wavelength"]
        .iter()
        .zip([was.depth, was.draft, was.wavelength])
        .zip(new_layout)
    {
        if (then - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Ok(Some(format!(
                "ran with a {name} of {then} m where the case now gives {now} m"
            )));
        }
    }
    let expected = force_header(rc);
    let forces_csv = job_dir(out, &run.job).join("forces.csv");
    let columns: Vec<String> = csv::Reader::from_path(&forces_csv)
        .and_then(|mut r| r.headers().map(|h| h.iter().map(String::from).collect()))
        .with_context(|| format!("reading {}", forces_csv.display()))?;
    if columns != expected {
        return Ok(Some(format!(
            "has the force columns {} in its forces.csv where the case's modes give {}",
            columns.join(","),
            expected.join(",")
        )));
    }
    Ok(None)
}

/// Where a finished job was analysed with the rest run's forces subtracted and the case
/// no longer asks for that, or the other way round: the phrase for the refusal.
pub(super) fn rest_run_changed(rc: &RadiationCase, old: &JobReport) -> Option<String> {
    let (then, now) = (old.rest_run.is_some(), rc.spec.rest_run);
    (then != now).then(|| {
        format!(
            "was analysed {} the rest run's forces subtracted where the case now has \
             radiation.rest_run = {now}; `sweep --reanalyse` analyses it again as the case \
             asks (after `run --rest` where the rest run has not run)",
            if then { "with" } else { "without" }
        )
    })
}

/// What to do about a finished job that [`changed_since_run`] finds changed.
pub(super) const RERUN_HINT: &str = "`run --rerun` runs it again from the start, or give the \
     changed case another --out";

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
        let fresh = PhaseAverage::new(spec, &run.layout, run.motion.start, job.period());
        let pa = PhaseAverage::resume_or(fresh, &dir, true)?;
        crate::commands::phase_average::write_outputs(&pa, &run.layout, &dir)?;
    }
    Ok(analyse_job(rc, &run, out, sim, rest.as_ref())?)
}
