//! How many space dimensions a run has: a native 2-D run in the x–z plane, or 3-D.
//!
//! A 2-D run is a plane of particles at one y, with no neighbours off that plane: the
//! kernel takes its 2-D normalisation ([`crate::kernel::Wendland`]), a particle's mass
//! is ρ₀ dx² (kg per metre of y), and every force it returns is per metre of y. It is
//! what a quasi-2-D periodic slab approximates, at a fifth of the neighbours (about 50
//! within 2h = 4 dx against about 270 with the slab's images).

use serde::{Deserialize, Serialize};

use crate::SphError;
use crate::ghosts::{Axis, DomainCondition};
use crate::simulation::Setup;

/// Space dimensions of a run (`fluid.dimensions`, 2 or 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub enum Dimensions {
    /// The x–z plane; masses and forces per metre of y.
    Two,
    /// Three dimensions.
    #[default]
    Three,
}

impl Dimensions {
    /// 2 or 3.
    pub fn count(self) -> usize {
        match self {
            Dimensions::Two => 2,
            Dimensions::Three => 3,
        }
    }

    /// A 2-D run in the x–z plane.
    pub fn is_planar(self) -> bool {
        self == Dimensions::Two
    }

    /// The volume (2-D: area) of one lattice particle of spacing dx, dx² or dx³.
    pub fn lattice_volume(self, dx: f64) -> f64 {
        dx.powi(self.count() as i32)
    }
}

impl TryFrom<u8> for Dimensions {
    type Error = String;

    fn try_from(v: u8) -> Result<Self, String> {
        match v {
            2 => Ok(Dimensions::Two),
            3 => Ok(Dimensions::Three),
            _ => Err(format!(
                "must be 2 (a native 2-D run in the x–z plane) or 3 (got {v})"
            )),
        }
    }
}

impl From<Dimensions> for u8 {
    fn from(d: Dimensions) -> u8 {
        d.count() as u8
    }
}

/// Checks that a 2-D set-up lies in one x–z plane and returns that plane's y: every
/// particle at one y, no motion of the body out of the plane, and no periodic image,
/// symmetry plane or damping zone along y (there is no y to have them in).
pub(crate) fn plane_of(setup: &Setup) -> Result<f64, SphError> {
    let key = "fluid.dimensions";
    let parts = &setup.particles;
    let y = parts.pos.first().map_or(0.0, |p| p[1]);
    if let Some(i) = (0..parts.len()).find(|&i| parts.pos[i][1] != y) {
        return Err(SphError::invalid(
            key,
            format!(
                "= 2 needs every particle in one x–z plane, but {:?} particle {} lies at y = {} m and the first at y = {y} m (a slab of several layers needs fluid.dimensions = 3)",
                parts.kind[i], parts.id[i], parts.pos[i][1]
            ),
        ));
    }
    let body = &setup.body;
    let out_of_plane = body
        .motion
        .iter()
        .chain(&body.projection)
        .any(|f| f.iter().any(|v| v[1] != 0.0));
    if out_of_plane {
        return Err(SphError::invalid(
            key,
            "= 2, but the body's motion or a projection field has a y component",
        ));
    }
    for c in &setup.conditions {
        let axis = match *c {
            DomainCondition::Periodic { axis, .. } | DomainCondition::Mirror { axis, .. } => axis,
        };
        if axis == Axis::Y {
            return Err(SphError::invalid(
                key,
                format!(
                    "= 2 has no y axis for the condition {c:?}; a periodic slab needs fluid.dimensions = 3"
                ),
            ));
        }
    }
    if let Some(z) = setup.damping.iter().find(|z| z.axis == Axis::Y) {
        return Err(SphError::invalid(
            key,
            format!("= 2 has no y axis for the damping zone {z:?}"),
        ));
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::Dimensions;

    #[derive(serde::Deserialize, serde::Serialize, Debug, PartialEq)]
    struct Table {
        dimensions: Dimensions,
    }

    #[test]
    fn reads_and_writes_as_a_number_and_refuses_others() {
        let t: Table = toml::from_str("dimensions = 2").unwrap();
        assert_eq!(t.dimensions, Dimensions::Two);
        assert_eq!(toml::to_string(&t).unwrap().trim(), "dimensions = 2");
        let e = toml::from_str::<Table>("dimensions = 1")
            .unwrap_err()
            .to_string();
        assert!(e.contains("must be 2") && e.contains("got 1"), "{e}");
        assert_eq!(Dimensions::Two.lattice_volume(0.5), 0.25);
        assert_eq!(Dimensions::Three.lattice_volume(0.5), 0.125);
    }
}
