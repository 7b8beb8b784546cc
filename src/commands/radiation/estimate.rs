//! Run-time estimates for `check`: each space's rate of the case's scheme, measured on
//! this machine once a command (`fluid_sph::cost`), and the jobs' estimates from it.

use std::time::Duration;

use anyhow::{Context, Result};
use fluid_sph::SchemeSpec;
use fluid_sph::cost::{MeasuredRate, Space};

/// Wall-clock time spent measuring a rate: long enough for a few steps of the 3-D
/// calibration tank at h = 2 dx on one thread, short against a `check`.
pub(crate) const CALIBRATION_TIME: Duration = Duration::from_millis(300);

/// The measured rates of one scheme, by space, each measured when first asked for.
pub(crate) struct Rates {
    scheme: SchemeSpec,
    measured: Vec<MeasuredRate>,
}

impl Rates {
    pub(crate) fn new(scheme: &SchemeSpec) -> Self {
        Self {
            scheme: scheme.clone(),
            measured: Vec::new(),
        }
    }

    /// The rate in `space`, measured now if it has not been.
    pub(crate) fn of(&mut self, space: Space) -> Result<MeasuredRate> {
        if let Some(r) = self.measured.iter().find(|r| r.space == space) {
            return Ok(*r);
        }
        let r = MeasuredRate::measure(&self.scheme, space, CALIBRATION_TIME)
            .with_context(|| format!("measuring this machine's rate in {}", space.describe()))?;
        self.measured.push(r);
        Ok(r)
    }

    /// What was measured, a line each.
    pub(crate) fn describe(&self) -> Vec<String> {
        self.measured
            .iter()
            .map(|r| format!("est. time at {}", r.describe()))
            .collect()
    }
}
