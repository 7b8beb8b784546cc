//! The numerical wave tank of a radiation run: a box hull of boundary particles at its
//! draft in still water, a wave zone and a damping zone around it (sized in radiated
//! wavelengths from the finite-depth dispersion relation, the paper's §2.4: wave zone
//! about 2λ, damping zone about λ), walls, and optional symmetry planes.
//!
//! Frames: the tank frame has z up from the tank bottom and the free surface at
//! z = depth. The hull frame has x from the stern, y from the centreline and z from the
//! keel; mode shapes are evaluated there.
//!
//! Every length is rounded to whole particle spacings so that the hull's faces lie on
//! the lattice and the fluid–body spacing is dx everywhere; the draft in particular
//! becomes round(T/dx)·dx (reported by `check`).

use serde::{Deserialize, Serialize};

use crate::CouplingError;
use crate::bilge::RoundedSection;
use crate::dispersion::wavelength;
use fluid_sph::setup::{
    Faces, add_boundary_points, add_points, add_tank_walls, box_shell, carve, lattice,
    shell_ghost_offsets,
};
use fluid_sph::{
    Axis, Constants, DampingZone, Dimensions, DomainCondition, Kind, LinearBody, Particles,
    SchemeSpec, Setup,
};
use modes::{DisplacementModel, Mode};

mod checks;
mod layout;

pub use checks::*;
pub use layout::*;

/// Main particulars of the box hull.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoxHull {
    /// Length L (along x).
    pub length: f64,
    /// Breadth B (along y).
    pub breadth: f64,
    /// Depth D, keel to deck.
    pub depth: f64,
    /// Draft T.
    pub draft: f64,
    /// Shape of a 2-D section run's cross-section [box].
    #[serde(default)]
    pub section: SectionShape,
    /// Radius of the box section's two bilges, the rounded lower corners (m; 2-D
    /// section runs only) [0: sharp].
    #[serde(default)]
    pub bilge_radius: f64,
}

/// Cross-section of a quasi-2-D section run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SectionShape {
    /// A rectangle B × D at draft T.
    #[default]
    Box,
    /// A circle of diameter B whose keel is at depth T: centred on the waterline when
    /// T = B/2 (the half-immersed circular cylinder of Ursell, 1949, a hull without
    /// corners), or fully submerged when T ≥ B + 2 dx (a body whose radiated waves are
    /// weak, so its damping shows the scheme's own dissipation round a moving body).
    Circle,
}

impl BoxHull {
    /// A box section of breadth B and draft T with its deck `depth` above the keel,
    /// sharp bilges, per metre of length (a 2-D section run's hull).
    pub fn box_section(breadth: f64, draft: f64, depth: f64) -> Self {
        Self {
            length: 1.0,
            breadth,
            depth,
            draft,
            section: SectionShape::Box,
            bilge_radius: 0.0,
        }
    }

    /// A circular section whose top is below the still water (its draft, the depth of
    /// its keel, exceeds its radius).
    pub fn is_submerged(&self) -> bool {
        self.section == SectionShape::Circle && self.draft > 0.5 * self.breadth * (1.0 + 1e-9)
    }
}

pub(super) fn d_wave() -> f64 {
    2.0
}
pub(super) fn d_damp() -> f64 {
    1.0
}
pub(super) fn d_true() -> bool {
    true
}
pub(super) fn d_layers() -> usize {
    2
}

/// `[tank]` of a radiation case: every length may be given in metres, or follows from
/// the radiated wavelength at each frequency.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TankDesign {
    /// Water depth (m).
    pub depth: f64,
    /// Wave zone between the hull and the damping zone, in wavelengths [2].
    #[serde(default = "d_wave")]
    pub wave_zone_wavelengths: f64,
    /// Damping zone, in wavelengths [1].
    #[serde(default = "d_damp")]
    pub damping_zone_wavelengths: f64,
    /// Wave zone in metres (overrides the wavelength rule).
    #[serde(default)]
    pub wave_zone: Option<f64>,
    /// Damping zone in metres (overrides the wavelength rule).
    #[serde(default)]
    pub damping_zone: Option<f64>,
    /// Damping strength σ_max (1/s) [10/T of a wave as long as the zone].
    #[serde(default)]
    pub damping_strength: Option<f64>,
    /// Simulate y ≥ 0 only, with a symmetry plane on the centreline [true]; the
    /// coefficients are always for the whole body.
    #[serde(default = "d_true")]
    pub half: bool,
    /// Height of the tank walls above the still water (m) [hull freeboard].
    #[serde(default)]
    pub wall_height: Option<f64>,
    /// Boundary particle layers of walls and hull [2, as in the paper].
    #[serde(default = "d_layers")]
    pub layers: usize,
}

impl TankDesign {
    /// A tank of water `depth` with every other key at the default a case file gets.
    pub fn with_depth(depth: f64) -> Self {
        Self {
            depth,
            wave_zone_wavelengths: d_wave(),
            damping_zone_wavelengths: d_damp(),
            wave_zone: None,
            damping_zone: None,
            damping_strength: None,
            half: d_true(),
            wall_height: None,
            layers: d_layers(),
        }
    }
}

/// Round to whole spacings (at least one).
pub(super) fn snap(x: f64, dx: f64) -> f64 {
    (x / dx).round().max(1.0) * dx
}

/// Fluid lattice points, body points and the body points' mDBC ghost offsets.
pub(super) type SectionParticles = (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<[f64; 3]>);

impl TankLayout {
    /// Where this tank's fluid lives, for a run's cost: the plane of a native 2-D
    /// section, the quasi-2-D slab, or a 3-D tank.
    pub fn space(&self) -> fluid_sph::cost::Space {
        use fluid_sph::cost::Space;
        match (self.slab.is_some(), self.planar) {
            (_, true) => Space::Plane,
            (true, false) => Space::Slab,
            (false, false) => Space::ThreeD,
        }
    }
}
