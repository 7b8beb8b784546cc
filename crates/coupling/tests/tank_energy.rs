//! The density diffusion's power in the still radiation tank: Fourtakas et al.'s
//! diffusion, moving the tank's small density deviations about as the lattice settles,
//! shifts volume between depths against the hydrostatic pressure. That power, of either
//! sign and unrelated to any motion, is what made the diffusion's measured power come
//! out negative in every forced run; `Dissipation::density_diffusion_hydrostatic`
//! separates it. In the default case's still tank (2-D, T/4) it is larger than the
//! whole (−230 W/m of −199 W/m over 2–3 s), and the rest, the diffusion of the
//! pressure's deviations from hydrostatic, is a loss (+31 W/m), as a diffusion of a
//! field should be.

use coupling::{BoxHull, TankDesign, TankLayout};
use fluid_sph::{AtRest, BoundaryModel, Dimensions, SchemeSpec, Simulation};
use modes::{DisplacementModel, Mode};

#[test]
fn in_the_still_tank_the_diffusion_power_is_its_hydrostatic_part() {
    let hull = BoxHull::box_section(2.0, 1.0, 2.0);
    let design = TankDesign {
        half: false,
        layers: 4,
        ..TankDesign::with_depth(5.0)
    };
    let dx = 0.25;
    let layout = TankLayout::section(&hull, &design, 2.5057, 9.81, dx, 1, Dimensions::Two).unwrap();
    let mut scheme = SchemeSpec::with_dx(dx);
    scheme.dimensions = Some(Dimensions::Two);
    scheme.h_coefficient = 2.0;
    scheme.boundary = BoundaryModel::Mdbc;
    let heave = Mode::heave(1.0);
    let setup = layout
        .build(
            &scheme,
            std::slice::from_ref(&heave),
            std::slice::from_ref(&heave),
            DisplacementModel::Vertical,
        )
        .unwrap();
    let mut sim = Simulation::new(setup).unwrap();
    let mut drv = AtRest(1);
    let (mut total, mut hydrostatic, mut n) = (0.0, 0.0, 0);
    while sim.time() < 3.0 {
        sim.step(&mut drv).unwrap();
        if sim.time() > 2.0 && sim.steps().is_multiple_of(20) {
            let d = sim.dissipation_below(Some(layout.depth)).unwrap();
            total += d.density_diffusion;
            hydrostatic += d.density_diffusion_hydrostatic;
            n += 1;
        }
    }
    let (total, hydrostatic) = (total / n as f64, hydrostatic / n as f64);
    eprintln!(
        "still tank, 2-3 s: density diffusion {total:.4e} W/m, its hydrostatic part {hydrostatic:.4e} W/m, the rest {:.4e} W/m",
        total - hydrostatic
    );
    let rest = total - hydrostatic;
    assert!(
        rest > 0.0,
        "the diffusion of the deviations gives energy: {rest} W/m"
    );
    assert!(
        hydrostatic.abs() > rest,
        "{hydrostatic} W/m hydrostatic, {rest} W/m the rest"
    );
}
