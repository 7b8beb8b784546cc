//! A radiation case as the jobs need it: the sweep, the hull, the modes that move the
//! body and receive the projected force, and the SPH scheme with the water's density
//! and gravity; assembled from a case file by the binary, laid out here job by job.

use fluid_sph::SchemeSpec;
use modes::{DisplacementModel, Mode};

use crate::CouplingError;
use crate::geometry::BoxHull;
use crate::radiation::{Job, RadiationRun, RadiationSpec};

/// Everything a radiation job needs.
#[derive(Debug, Clone)]
pub struct RadiationCase {
    /// The sweep.
    pub spec: RadiationSpec,
    /// The hull.
    pub hull: BoxHull,
    /// Scheme, with ρ₀ and g from `[water]`.
    pub scheme: SchemeSpec,
    /// The modes that move the body and receive the projected force.
    pub modes: Vec<Mode>,
    /// Kinematics of the modes.
    pub kinematics: DisplacementModel,
    /// Water density.
    pub density: f64,
    /// Name of the case.
    pub name: String,
    /// `--force`: jobs larger than the machine's available memory are not refused.
    pub force_memory: bool,
    /// The case's command-line changes as `--set` takes them (`fluid.dx=0.125`), which
    /// a parallel sweep passes on to its jobs.
    pub settings: Vec<String>,
}

impl RadiationCase {
    /// The jobs of the sweep.
    pub fn jobs(&self) -> Vec<Job> {
        self.spec.jobs()
    }

    /// Lays out a job.
    pub fn run_for(&self, job: &Job) -> Result<RadiationRun, CouplingError> {
        RadiationRun::new(
            job,
            &self.hull,
            &self.modes,
            &self.scheme,
            self.spec.section_layers,
        )
    }
}
