//! Weakly compressible SPH (WCSPH) after §2 of Ramli, Temarel & Tan: quintic Wendland
//! kernel, Tait equation of state, continuity with δ-SPH density diffusion, momentum
//! with Monaghan artificial viscosity, dynamic boundary particles, symplectic time
//! integration with a variable time step, damping zones, periodic boundaries and
//! symmetry planes.
//!
//! The fluid knows nothing of modes or beams: a body is a set of boundary particles
//! moved by generalised coordinates through fixed displacement fields, and the fluid
//! returns the forces projected on fields it is given ([`body`]).

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod body;
pub mod cases;
pub mod checkpoint;
pub mod cost;
pub mod cpu;
pub mod damping;
pub mod dimensions;
pub mod energy;
pub mod eos;
pub mod files;
pub mod ghosts;
pub mod gpu;
pub mod grid;
pub mod kernel;
pub mod memory;
pub mod particles;
pub mod probes;
pub mod roughness;
pub mod scheme;
pub mod setup;
pub mod simulation;
pub mod standing_wave;
pub mod vtk;

pub use body::{AtRest, BodyDriver, Kinematics, LinearBody, Prescribed};
pub use damping::DampingZone;
pub use dimensions::Dimensions;
pub use energy::{Dissipation, FluidEnergy};
pub use ghosts::{Axis, DomainCondition};
pub use particles::{Kind, Particles};
pub use scheme::{BoundaryModel, Constants, DensityDiffusion, SchemeSpec, Settling};
pub use simulation::{Bounds, Setup, Simulation, StepInfo};

/// Errors of the fluid solver.
#[derive(Debug, thiserror::Error)]
pub enum SphError {
    /// A setting is out of range; `key` names it as in the case file.
    #[error("{key}: {reason}")]
    Invalid {
        /// Dotted key.
        key: String,
        /// Why.
        reason: String,
    },
    /// The run went unstable; the message says where and when.
    #[error("the run went unstable {0}")]
    Unstable(String),
    /// Reading or writing files.
    #[error("{0}")]
    Io(String),
}

impl SphError {
    /// An `Invalid` error.
    pub fn invalid(key: impl Into<String>, reason: impl Into<String>) -> Self {
        SphError::Invalid {
            key: key.into(),
            reason: reason.into(),
        }
    }
}
