//! Mode shapes of a hull girder — rigid heave and pitch, elastic vertical bending
//! modes from finite elements or closed form, and polynomial fits of them — with their
//! evaluation at 3-D points, normalisation, generalised mass, stiffness and hydrostatic
//! restoring, and the projection of point forces onto modes (F_r = Σ_k f_k · φ_r(x_k)).
//!
//! Conventions: x runs from the stern (0) to the bow (L), z is up, and a mode's
//! generalised coordinate is its bow displacement when normalised to the bow.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod displacement;
pub mod free_free;
pub mod generalised;
pub mod hermite;
pub mod mode;
pub mod polynomial;
pub mod quadrature;
pub mod shape;

pub use displacement::{DisplacementModel, ModalBasis, project_forces};
pub use free_free::{FreeFreeShape, free_free_beta_l, free_free_omega};
pub use generalised::{PointMass, generalised_mass, generalised_stiffness, restoring_matrix};
pub use hermite::HermiteShape;
pub use mode::{Mode, ModeKind, Normalisation, Parity};
pub use polynomial::{Polynomial, PolynomialFit, fit_polynomial};
pub use shape::Shape;
