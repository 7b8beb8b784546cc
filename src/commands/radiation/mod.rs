//! `hydroelastic run`, `sweep` and `check`: forced-oscillation radiation runs and
//! their coefficient tables.
//!
//! Each (mode, ω) job runs in its own folder `<out>/<mode>-w<ω>/` with `forces.csv`
//! (time, q, q̇ and the raw whole-body generalised forces), `waves.csv` when wave
//! probes are asked for, checkpoints, and `result.json` and `windows.csv` once analysed; a sweep (and
//! `run`) skips jobs whose `result.json` exists, refusing one that the case no longer
//! lays out as it ran, and collects all of them into `coefficients.csv`, a WAMIT-style
//! `coefficients.1` and plots.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::case::Case;
use coupling::energy_regions::REGIONS;
use coupling::fourier::ANALYSIS_REVISION;
use coupling::job_analysis::{Simulated, analyse_job, read_report, scheme_record};
pub use coupling::job_record::{JobReport, history_from_table, job_dir};
use coupling::numeric_csv::NumericCsv;
use coupling::radiation_case::RadiationCase;
use coupling::{Coefficient, ForceHistory, Job, RadiationRun};

mod check;
mod consistency;
mod estimate;
mod job;
mod parallel;
mod provenance;
mod report;
mod rest;
mod sweep;

pub use check::*;
pub use consistency::*;
pub(crate) use estimate::*;
pub use job::*;
pub use parallel::*;
use provenance::*;
use report::*;
pub use rest::*;
pub use sweep::*;

#[cfg(test)]
mod tests {
    use super::*;

    /// Jobs go one to each GPU before a second to any, and a GPU freed by a finished
    /// job takes the next.
    #[test]
    fn a_parallel_sweep_spreads_its_jobs_over_the_gpus() {
        let mut given: Vec<usize> = Vec::new();
        for _ in 0..5 {
            let g = least_loaded_gpu(given.iter().copied(), 2);
            given.push(g);
        }
        assert_eq!(given, vec![0, 1, 0, 1, 0]);
        // the job on GPU 1 at index 1 finishes
        given.remove(1);
        assert_eq!(least_loaded_gpu(given.iter().copied(), 2), 1);
        assert_eq!(least_loaded_gpu(std::iter::empty(), 3), 0);
    }

    /// One rest run serves every mode at its frequency: a sweep runs it for the first
    /// mode, and the other modes' jobs must take it (they were refused for its mode
    /// before), while a rest run of another tank is still refused, by its key.
    #[test]
    fn a_rest_run_serves_every_mode_at_its_frequency_but_not_another_tank() {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("cases/barge-coarse.toml")).unwrap();
        let text = text
            .split("[reference]")
            .next()
            .unwrap()
            .replace("modes = [", "rest_run = true\nmodes = [");
        let case = Case::parse(&text).unwrap();
        let rc = coupling::radiation_case::from_case(&case).unwrap();
        let jobs = rc.jobs();
        let (heave, bending) = (
            jobs.iter().find(|j| j.mode == "heave").unwrap(),
            jobs.iter().find(|j| j.mode == "2VB").unwrap(),
        );
        assert_eq!(heave.rest_folder(), bending.rest_folder());
        let out = std::env::temp_dir().join(format!("rest-record-{}", std::process::id()));
        let dir = out.join(heave.rest_folder());
        std::fs::create_dir_all(&dir).unwrap();
        let record = RestDone {
            job: heave.at_rest(),
            scheme: scheme_record(&rc),
            hull: Some(rc.hull),
        };
        std::fs::write(
            dir.join(REST_DONE),
            serde_json::to_string_pretty(&record).unwrap(),
        )
        .unwrap();
        check_rest_run(&rc, heave, &out).unwrap();
        check_rest_run(&rc, bending, &out).unwrap();
        let deeper = Case::parse(&text.replace("depth = 15.0", "depth = 16.0")).unwrap();
        let deeper = coupling::radiation_case::from_case(&deeper).unwrap();
        let job = deeper.jobs().into_iter().find(|j| j.mode == "2VB").unwrap();
        let e = check_rest_run(&deeper, &job, &out).unwrap_err().to_string();
        assert!(e.contains("tank.depth = 15"), "{e}");
        std::fs::remove_dir_all(&out).ok();
    }

    /// The coarse barges (three spacings over the draft) are warned of, the default
    /// rectangle (four) and the paper's barge (dx = 1 m, 5.6) are not.
    #[test]
    fn a_draft_of_three_spacings_is_warned_of() {
        let w = describe_coarse_draft(5.575, 5.575 / 3.0).expect("a warning at T/3");
        assert!(
            w.contains("3.0 particle spacings") && w.contains("1.1150 m"),
            "{w}"
        );
        assert_eq!(describe_coarse_draft(1.0, 0.25), None);
        assert_eq!(describe_coarse_draft(5.575, 1.0), None);
    }
}
