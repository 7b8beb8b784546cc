//! What a finished job ran with, against what the case now asks for. A job's record
//! (`result.json`, a rest run's `rest.done`) keeps its job, its `[fluid]` scheme and its
//! hull as the case's own types; a sweep that finds a finished job of another case
//! refuses it, naming the first key that differs and both values, so that no table
//! mixes runs of two cases.

use std::path::Path;

use fluid_sph::SchemeSpec;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::CouplingError;
use crate::geometry::BoxHull;
use crate::job_record::{JobReport, force_header, job_dir};
use crate::radiation::{Job, RadiationRun};
use crate::radiation_case::RadiationCase;

/// The scheme a job runs with as its record keeps it: the case's `[fluid]` settings,
/// less the backend and its whole-step switch, which change how the same scheme is
/// computed, not what (the GPU backend's tests hold it to the CPU's). Those two are
/// left out of the file and read back as their defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeRecord(SchemeSpec);

impl SchemeRecord {
    /// The record of `scheme`.
    pub fn of(scheme: &SchemeSpec) -> Self {
        let defaults = SchemeSpec::with_dx(scheme.dx);
        Self(SchemeSpec {
            backend: defaults.backend,
            gpu_whole_step: defaults.gpu_whole_step,
            ..scheme.clone()
        })
    }

    /// The scheme recorded.
    pub fn scheme(&self) -> &SchemeSpec {
        &self.0
    }
}

impl Serialize for SchemeRecord {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut v = serde_json::to_value(&self.0).map_err(serde::ser::Error::custom)?;
        if let Some(o) = v.as_object_mut() {
            o.remove("backend");
            o.remove("gpu_whole_step");
        }
        v.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for SchemeRecord {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        SchemeSpec::deserialize(deserializer).map(|s| Self::of(&s))
    }
}

/// A setting in which two records differ: its dotted key as in the case file and its
/// value in each, as they are written there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Change {
    /// Dotted key (`fluid.dx`, `tank.depth`).
    pub key: String,
    /// The value the finished run had ("nothing" where it had none).
    pub then: String,
    /// The value the case now gives.
    pub now: String,
}

impl std::fmt::Display for Change {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "ran with {} = {} where the case now gives {}",
            self.key, self.then, self.now
        )
    }
}

/// A record that does not serialise (it always does: numbers and strings).
pub(crate) fn record_error(e: serde_json::Error) -> CouplingError {
    CouplingError::Io(format!("the job's record: {e}"))
}

/// The first key (under `prefix`) at which two records of one type differ, the fields
/// taken in the order they are written.
pub fn first_difference<T: Serialize>(
    then: &T,
    now: &T,
    prefix: &str,
) -> Result<Option<Change>, CouplingError> {
    let (a, b) = (
        serde_json::to_value(then).map_err(record_error)?,
        serde_json::to_value(now).map_err(record_error)?,
    );
    Ok(value_difference(&a, &b, prefix))
}

/// [`first_difference`] on the records' written forms.
fn value_difference(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> Option<Change> {
    use serde_json::Value;
    let change = |key: String, then: String, now: String| Change { key, then, now };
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
                    Some(w) => value_difference(v, w, &key(k)),
                    None => Some(change(key(k), v.to_string(), "nothing".into())),
                })
                .or_else(|| {
                    y.iter()
                        .find(|(k, _)| !x.contains_key(*k))
                        .map(|(k, w)| change(key(k), "nothing".into(), w.to_string()))
                })
        }
        _ if a != b => Some(change(path.to_string(), a.to_string(), b.to_string())),
        _ => None,
    }
}

/// The first setting in which a finished run's job, or the scheme or hull it recorded
/// (none in folders from before they were), differs from what the case now gives for
/// `job`: the job first, then the scheme, then the hull.
pub fn settings_change(
    rc: &RadiationCase,
    was_job: &Job,
    job: &Job,
    was_scheme: Option<&SchemeRecord>,
    was_hull: Option<&BoxHull>,
) -> Result<Option<Change>, CouplingError> {
    if let Some(change) = first_difference(was_job, job, "")? {
        return Ok(Some(change));
    }
    if let Some(then) = was_scheme
        && let Some(change) = first_difference(then, &SchemeRecord::of(&rc.scheme), "fluid")?
    {
        return Ok(Some(change));
    }
    match was_hull {
        Some(then) => first_difference(then, &rc.hull, "hull"),
        None => Ok(None),
    }
}

/// How the finished job in `out` ran otherwise than the case now lays it out, as a
/// phrase naming the first setting that differs ("ran with tank.depth = 5.0 where the
/// case now gives 6.0"): its motion and tank, scheme and hull ([`settings_change`]),
/// depth, draft and wavelength, and the force columns of its `forces.csv`; `None` if it
/// is the same job.
pub fn changed_since_run(
    rc: &RadiationCase,
    run: &RadiationRun,
    old: &JobReport,
    out: &Path,
) -> Result<Option<String>, CouplingError> {
    let was = &old.result;
    if let Some(change) = settings_change(
        rc,
        &was.job,
        &run.job,
        old.scheme.as_ref(),
        old.hull.as_ref(),
    )? {
        return Ok(Some(change.to_string()));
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
        .map_err(|e| CouplingError::Io(format!("reading {}: {e}", forces_csv.display())))?;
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
pub fn rest_run_changed(rc: &RadiationCase, old: &JobReport) -> Option<String> {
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
pub const RERUN_HINT: &str = "`run --rerun` runs it again from the start, or give the \
     changed case another --out";

#[cfg(test)]
mod tests {
    use super::*;

    /// A recorded scheme reads back equal to the case that wrote it, or `sweep` refuses
    /// its own finished jobs: dx = draft/3 of the coarse barge (1.8583333333333334) read
    /// back as 1.8583333333333336 before serde_json's `float_roundtrip` parsing was
    /// turned on. The backend is not recorded, and a one-ulp change of dx is a change,
    /// named by its key.
    #[test]
    fn a_recorded_scheme_reads_back_equal_and_a_change_is_named() {
        let mut scheme = SchemeSpec::with_dx(5.575 / 3.0);
        scheme.gpu_whole_step = false;
        let text = serde_json::to_string_pretty(&SchemeRecord::of(&scheme)).unwrap();
        assert!(
            !text.contains("gpu_whole_step") && !text.contains("backend"),
            "{text}"
        );
        let then: SchemeRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(then, SchemeRecord::of(&scheme));
        assert_eq!(
            first_difference(&then, &SchemeRecord::of(&scheme), "fluid").unwrap(),
            None
        );
        let mut changed = scheme.clone();
        changed.dx = f64::from_bits(scheme.dx.to_bits() + 1);
        let change = first_difference(&then, &SchemeRecord::of(&changed), "fluid")
            .unwrap()
            .expect("a one-ulp change of dx is a change");
        assert_eq!(change.key, "fluid.dx");
        assert_eq!(change.then, "1.8583333333333334");
    }

    /// A record without a key the build now has (written before the key existed) reads
    /// as that key's default, so it compares equal to a case that leaves it out and
    /// differs, by that key, from one that sets it.
    #[test]
    fn a_record_from_before_a_key_existed_reads_as_its_default() {
        let scheme = SchemeSpec::with_dx(0.25);
        let mut v = serde_json::to_value(SchemeRecord::of(&scheme)).unwrap();
        v.as_object_mut().unwrap().remove("laminar_viscosity");
        let then: SchemeRecord = serde_json::from_value(v).unwrap();
        assert_eq!(then, SchemeRecord::of(&scheme));
        let mut now = scheme.clone();
        now.laminar_viscosity = 1e-6;
        let change = first_difference(&then, &SchemeRecord::of(&now), "fluid")
            .unwrap()
            .unwrap();
        assert_eq!(
            change.to_string(),
            "ran with fluid.laminar_viscosity = 0.0 where the case now gives 1e-6"
        );
    }
}
