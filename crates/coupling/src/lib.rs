//! Fluid–structure coupling through the hull's modes: forced-oscillation radiation
//! runs and their Fourier analysis into generalised added mass and damping
//! (Ramli, Temarel & Tan, §2.5–2.6), the numerical wave tank they run in, and the
//! coefficient tables (CSV, WAMIT `.1`).

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod bilge;
pub mod case;
pub mod consistency;
pub mod convergence;
pub mod coupled;
pub mod coupled_run;
pub mod dataset;
pub mod decay_check;
pub mod dispersion;
pub mod dry_modes;
pub mod energy_budget;
pub mod energy_regions;
pub mod forcing;
pub mod fourier;
pub mod geometry;
pub mod hydrostatics;
pub mod job_analysis;
pub mod job_record;
pub mod job_store;
pub mod modal;
pub mod numeric_csv;
pub mod pair_checks;
pub mod phase_average;
pub mod provenance;
pub mod radiation;
pub mod radiation_case;
pub mod radiation_job;
pub mod reference;
pub mod reference_comparison;
pub mod rest_force;
pub mod runner;
pub mod section_space;
pub mod table;
pub mod wamit;

pub use coupled::{CoupledSpec, ModeSettings};
pub use forcing::ForcedMotion;
pub use geometry::{BoxHull, SectionShape, TankDesign, TankLayout};
pub use modal::{HarmonicForce, ModalDof, ModalStructure};
pub use radiation::{ForceHistory, Job, JobResult, RadiationRun, RadiationSpec};
pub use table::Coefficient;

/// Errors of the coupling crate.
#[derive(Debug, thiserror::Error)]
pub enum CouplingError {
    /// A setting is out of range; `key` names it as in the case file.
    #[error("{key}: {reason}")]
    Invalid {
        /// Dotted key.
        key: String,
        /// Why.
        reason: String,
    },
    /// The force history cannot be analysed.
    #[error("{0}")]
    Analysis(String),
    /// Files.
    #[error("{0}")]
    Io(String),
    /// A case file: a table or key missing or out of range, a file it names that does
    /// not read; the message names it.
    #[error("{0}")]
    Case(String),
    /// From the fluid solver.
    #[error(transparent)]
    Fluid(#[from] fluid_sph::SphError),
}

/// Checks optional output intervals (s): each must be positive and finite when given.
pub(crate) fn check_intervals(items: &[(&str, Option<f64>)]) -> Result<(), CouplingError> {
    for (k, v) in items {
        if let Some(v) = v
            && !(v.is_finite() && *v > 0.0)
        {
            return Err(CouplingError::invalid(
                *k,
                format!("must be a positive time in seconds (got {v})"),
            ));
        }
    }
    Ok(())
}

impl CouplingError {
    /// An `Invalid` error.
    pub fn invalid(key: impl Into<String>, reason: impl Into<String>) -> Self {
        CouplingError::Invalid {
            key: key.into(),
            reason: reason.into(),
        }
    }
}
