//! Run-time estimates for `check`: each space's rate of the case's scheme, measured on
//! this machine once a command (`fluid_sph::cost`), and the jobs' estimates from it.

use std::time::Duration;

use fluid_sph::SchemeSpec;
use fluid_sph::cost::{MeasuredRate, Space};

/// Wall-clock time spent measuring a rate: long enough for a few steps of the 3-D
/// calibration tank at h = 2 dx on one thread, short against a `check`.
#[cfg(not(test))]
pub(crate) const CALIBRATION_TIME: Duration = Duration::from_millis(300);
/// In the binary's unit tests (the case-mutation property test checks 64 cases) the
/// calibration takes its five steps only: the solver's paths are run, the rate is not
/// what is tested.
#[cfg(test)]
pub(crate) const CALIBRATION_TIME: Duration = Duration::ZERO;

/// The measured rates of one scheme, by space, each measured when first asked for; a
/// space whose still tank did not run (a scheme that goes unstable at rest) has none,
/// and says why.
pub(crate) struct Rates {
    scheme: SchemeSpec,
    measured: Vec<(Space, Result<MeasuredRate, String>)>,
}

impl Rates {
    pub(crate) fn new(scheme: &SchemeSpec) -> Self {
        Self {
            scheme: scheme.clone(),
            measured: Vec::new(),
        }
    }

    /// The rate in `space`, measured now if it has not been; none where the
    /// calibration tank did not run.
    pub(crate) fn of(&mut self, space: Space) -> Option<MeasuredRate> {
        if let Some((_, r)) = self.measured.iter().find(|(s, _)| *s == space) {
            return r.as_ref().ok().copied();
        }
        let r =
            MeasuredRate::measure(&self.scheme, space, CALIBRATION_TIME).map_err(|e| e.to_string());
        let rate = r.as_ref().ok().copied();
        self.measured.push((space, r));
        rate
    }

    /// What was measured, a line each, and a warning for each space that could not be.
    pub(crate) fn describe(&self) -> Vec<String> {
        self.measured
            .iter()
            .map(|(space, r)| match r {
                Ok(r) => format!("est. time at {}", r.describe()),
                Err(e) => format!(
                    "warning: no run-time estimate in {}: a still tank of this scheme did not run ({e}); the case's runs may not either",
                    space.describe()
                ),
            })
            .collect()
    }
}
