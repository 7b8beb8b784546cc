//! The binary's side of a run (`coupling::runner` drives it): the progress display a
//! run reports to, the line that says a run resumed, and reading a finished marker
//! with a warning for one cut short.

use std::path::Path;

use anyhow::Result;

use crate::progress::Progress;
pub use coupling::runner::{CHECKPOINT, Recorder, RunPlan, RunSummary, Runner, SavedDriver};
use fluid_sph::{Simulation, StepInfo};

/// The record of the finished marker at `path` (`result.json`, `rest.done`,
/// `summary.json`), or `None` where the job has not finished. A marker that does not
/// read as its record (cut short by a run killed while writing it) is named in a
/// warning and moved aside ([`coupling::job_store::read_marker`]), so its job runs again,
/// from its checkpoint where it has one.
pub fn finished_record<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Option<T>> {
    use coupling::job_store::{Marker, read_marker};
    match read_marker(path).map_err(anyhow::Error::msg)? {
        Marker::Missing => Ok(None),
        Marker::Whole(t) => Ok(Some(t)),
        Marker::Broken { moved_to, reason } => {
            eprintln!(
                "warning: {} does not read as a finished record ({reason}): moved to {}; the job runs again, from its checkpoint where it has one",
                path.display(),
                moved_to.display()
            );
            Ok(None)
        }
    }
}

impl coupling::runner::RunProgress for Progress {
    fn update(&mut self, steps: u64, t: f64) {
        Progress::update(self, steps, t);
    }
    fn finish_as(&mut self, outcome: &str) {
        Progress::finish_as(self, outcome);
    }
}

/// Runs `runner` to its end with a progress display (a bar on a terminal, a line
/// every 15 s in a log, the output folder's progress file) after saying which backend
/// runs it.
pub fn run(
    runner: &mut Runner,
    sim: &mut Simulation,
    driver: &mut dyn SavedDriver,
    after_step: &mut dyn FnMut(&StepInfo, &mut Simulation, &mut Recorder) -> Result<()>,
) -> Result<RunSummary> {
    let mut progress = progress_for(runner, sim);
    runner.run(sim, driver, &mut progress, after_step)
}

/// The progress display of `runner`'s run of `sim`, after saying which backend runs it
/// (where the plan shows progress).
pub fn progress_for(runner: &Runner, sim: &Simulation) -> Progress {
    let plan = runner.plan();
    if plan.progress {
        eprintln!("{}: {}", plan.label, sim.backend_name());
    }
    Progress::new(
        plan.progress,
        &plan.label,
        sim.time(),
        plan.end_time,
        sim.particles().len(),
    )
    .with_status_file(runner.out())
}

/// Says on stdout that the run in `label` goes on from its checkpoint, and from when:
/// "heave-w1.2000: resumed from the checkpoint at t = 2.618000 s, step 438".
pub fn say_resumed(label: &str, sim: &Simulation) {
    println!(
        "{label}: resumed from the checkpoint at t = {:.6} s, step {}",
        sim.time(),
        sim.steps()
    );
}
