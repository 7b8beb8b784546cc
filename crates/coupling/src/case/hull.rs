//! `[hull]` and `[water]`.

use super::errors::{Result, bail};
use serde::{Deserialize, Serialize};

/// `[hull]`: a box hull (the paper's Table 1 barge is L 120, B 14, D 11.15, T 5.575 m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullSpec {
    /// Length L (m).
    pub length: f64,
    /// Breadth B (m).
    pub breadth: f64,
    /// Depth D, keel to deck (m).
    pub depth: f64,
    /// Draft T (m).
    pub draft: f64,
    /// Cross-section of a 2-D section run: "box" or "circle" (diameter B, keel at depth
    /// T: centred on the waterline with T = B/2, or submerged with T ≥ B + 2 dx, when
    /// the deck check does not apply) ["box"].
    #[serde(default)]
    pub section: crate::SectionShape,
    /// Radius of the box section's two bilges, its rounded lower corners (m; 2-D
    /// section runs only, at most B/2 and T) [0: sharp corners].
    #[serde(default)]
    pub bilge_radius: f64,
}

impl HullSpec {
    /// Checks the particulars.
    pub fn validate(&self) -> Result<()> {
        for (key, v) in [
            ("hull.length", self.length),
            ("hull.breadth", self.breadth),
            ("hull.depth", self.depth),
            ("hull.draft", self.draft),
        ] {
            if !(v.is_finite() && v > 0.0) {
                bail!("{key} must be a positive length in metres (got {v})");
            }
        }
        if !(self.bilge_radius.is_finite() && self.bilge_radius >= 0.0) {
            bail!(
                "hull.bilge_radius must be a length ≥ 0 in metres (got {})",
                self.bilge_radius
            );
        }
        if self.draft >= self.depth && !self.to_box_hull().is_submerged() {
            bail!(
                "hull.draft ({}) must be less than hull.depth ({}): the deck would be under water",
                self.draft,
                self.depth
            );
        }
        Ok(())
    }

    /// The particulars as the coupling crate's box hull.
    pub fn to_box_hull(&self) -> crate::BoxHull {
        crate::BoxHull {
            length: self.length,
            breadth: self.breadth,
            depth: self.depth,
            draft: self.draft,
            section: self.section,
            bilge_radius: self.bilge_radius,
        }
    }

    /// Displaced volume L·B·T.
    pub fn displacement_volume(&self) -> f64 {
        self.length * self.breadth * self.draft
    }
}

fn default_density() -> f64 {
    1025.0
}
fn default_gravity() -> f64 {
    9.81
}

/// `[water]`: density [1025 kg/m³, sea water] and gravity [9.81 m/s²].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaterSpec {
    /// Density ρ (kg/m³); also the SPH reference density ρ₀.
    #[serde(default = "default_density")]
    pub density: f64,
    /// Gravitational acceleration g (m/s²).
    #[serde(default = "default_gravity")]
    pub gravity: f64,
}

impl Default for WaterSpec {
    fn default() -> Self {
        Self {
            density: default_density(),
            gravity: default_gravity(),
        }
    }
}

impl WaterSpec {
    /// Checks the values.
    pub fn validate(&self) -> Result<()> {
        if !(self.density.is_finite() && self.density > 0.0) {
            bail!("water.density must be positive (got {})", self.density);
        }
        if !(self.gravity.is_finite() && self.gravity > 0.0) {
            bail!("water.gravity must be positive (got {})", self.gravity);
        }
        Ok(())
    }
}
