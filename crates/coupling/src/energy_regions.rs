//! Where in a 2-D section's tank the scheme dissipates the body's work: the regions an
//! energy budget is split into, so that a loss at the hull (the bilges' singular flow,
//! the boundary's rubbing) can be told from the loss of the radiated wave on its way
//! to the beach.

use crate::TankLayout;

/// The regions, in index order.
pub const REGIONS: [&str; 4] = ["bilge", "hull", "wave_zone", "damping_zone"];

/// The region of a tank-frame point of a 2-D section run: within T/2 of the bilge
/// (the keel's edge at x = B/2, z = keel, the sharp corner or the middle of a rounded
/// one), within T of the rest of the hull's wetted surface (side and bottom), the wave
/// zone beyond, and the damping zone. `None` for a barge, whose regions are not split.
pub fn section_region(layout: &TankLayout, p: &[f64; 3]) -> Option<usize> {
    layout.slab?;
    let half_b = layout.hull_hi[0];
    let keel = layout.hull_lo[2];
    let draft = layout.draft;
    let (x, z) = (p[0], p[2]);
    let corner = (x - half_b).hypot(z - keel);
    let outside = (x - half_b).max(0.0).hypot((keel - z).max(0.0));
    Some(if corner < 0.5 * draft {
        0
    } else if outside < draft {
        1
    } else if x <= half_b + layout.wave_zone {
        2
    } else {
        3
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BoxHull, TankDesign};

    #[test]
    fn points_fall_in_the_regions_round_the_section() {
        let hull = BoxHull::box_section(2.0, 1.0, 2.0);
        let l = TankLayout::section(
            &hull,
            &TankDesign::with_depth(5.0),
            2.5,
            9.81,
            0.25,
            1,
            fluid_sph::Dimensions::Two,
        )
        .unwrap();
        let keel = l.hull_lo[2];
        let region = |x: f64, z: f64| section_region(&l, &[x, 0.125, z]).unwrap();
        assert_eq!(region(1.1, keel - 0.1), 0);
        assert_eq!(region(0.3, keel - 0.6), 1);
        assert_eq!(region(1.6, keel + 0.7), 1);
        assert_eq!(region(4.0, 4.9), 2);
        assert_eq!(region(l.tank_hi[0] - 0.5, 4.9), 3);
        let barge =
            TankLayout::barge(&hull, &TankDesign::with_depth(5.0), 2.5, 9.81, 0.25).unwrap();
        assert_eq!(section_region(&barge, &[0.0; 3]), None);
    }
}
