//! `[modes]`: which dry modes, their normalisation, polynomial fits and kinematics.

use super::errors::{Result, bail};
use serde::{Deserialize, Serialize};

use super::HullSpec;
use modes::{DisplacementModel, Normalisation};

/// How a mode moves the points of a hull section.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DisplacementChoice {
    /// Vertical only (the paper's choice).
    #[default]
    Vertical,
    /// Plane sections rotate about the neutral axis.
    SectionRotation,
}

/// Which representation of the mode shapes drives the fluid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ShapeSource {
    /// The finite-element shapes themselves (exact for the beam model).
    #[default]
    Fe,
    /// The polynomial fits of degree `fit_degree` (what the paper fed DualSPHysics).
    Polynomial,
}

fn default_elastic() -> usize {
    2
}
fn default_fit_degree() -> usize {
    modes::polynomial::DEFAULT_FIT_DEGREE
}

/// `[modes]` table; every key has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModesSpec {
    /// Number of elastic modes after the rigid ones [2: 2VB and 3VB].
    #[serde(default = "default_elastic")]
    pub elastic: usize,
    /// "bow" (w(L) = 1, the paper's) or "mass" (unit generalised mass) ["bow"].
    #[serde(default)]
    pub normalisation: Normalisation,
    /// Degree of the polynomial fits [9, the smallest that fits 3VB to 1e-3].
    #[serde(default = "default_fit_degree")]
    pub fit_degree: usize,
    /// Shapes that drive the fluid: "fe" or "polynomial" ["fe"].
    #[serde(default)]
    pub shape_source: ShapeSource,
    /// "vertical" or "section-rotation" ["vertical"].
    #[serde(default)]
    pub displacement: DisplacementChoice,
    /// Height of the neutral axis above the keel (m); required with section rotation.
    #[serde(default)]
    pub neutral_axis_above_keel: Option<f64>,
}

impl Default for ModesSpec {
    fn default() -> Self {
        Self {
            elastic: default_elastic(),
            normalisation: Normalisation::default(),
            fit_degree: default_fit_degree(),
            shape_source: ShapeSource::default(),
            displacement: DisplacementChoice::default(),
            neutral_axis_above_keel: None,
        }
    }
}

impl ModesSpec {
    /// Checks the table against the hull.
    pub fn validate(&self, hull: &HullSpec) -> Result<()> {
        if self.fit_degree == 0 || self.fit_degree > 20 {
            bail!(
                "modes.fit_degree must be between 1 and 20 (got {}); degree 9 fits 3VB to 1e-3",
                self.fit_degree
            );
        }
        if self.elastic > 20 {
            bail!(
                "modes.elastic: {} elastic modes is more than the SPH resolution can use (at most 20)",
                self.elastic
            );
        }
        match (self.displacement, self.neutral_axis_above_keel) {
            (DisplacementChoice::SectionRotation, None) => bail!(
                "modes.neutral_axis_above_keel is required when modes.displacement = \"section-rotation\""
            ),
            (DisplacementChoice::SectionRotation, Some(z)) if !(0.0..=hull.depth).contains(&z) => {
                bail!(
                    "modes.neutral_axis_above_keel = {z} lies outside the hull (0 to hull.depth = {})",
                    hull.depth
                )
            }
            (DisplacementChoice::Vertical, Some(_)) => bail!(
                "modes.neutral_axis_above_keel is only used with modes.displacement = \"section-rotation\""
            ),
            _ => {}
        }
        Ok(())
    }

    /// The displacement model with z measured from the keel.
    pub fn displacement_model(&self) -> DisplacementModel {
        match self.displacement {
            DisplacementChoice::Vertical => DisplacementModel::Vertical,
            DisplacementChoice::SectionRotation => DisplacementModel::SectionRotation {
                neutral_axis_z: self.neutral_axis_above_keel.unwrap_or(0.0),
            },
        }
    }
}
