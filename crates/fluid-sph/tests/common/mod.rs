//! Set-ups shared by several test binaries.

use fluid_sph::cases::HydrostaticTank;
use fluid_sph::{Kind, SchemeSpec, Setup};

/// Adami's tank (`HydrostaticTank::adami`, native 2-D) at spacing `dx`, at full
/// gravity from the start (no ramp), every fluid particle sent along x at `speed`, so
/// that the water moves and meets the walls; `edit` adjusts the scheme first.
pub fn adami_tank_sent_along_x(dx: f64, speed: f64, edit: impl FnOnce(&mut SchemeSpec)) -> Setup {
    let tank = HydrostaticTank::adami(dx);
    let mut scheme = tank.scheme();
    scheme.gravity_ramp = None;
    edit(&mut scheme);
    let mut setup = tank.setup(scheme);
    let particles = &mut setup.particles;
    for (v, k) in particles.vel.iter_mut().zip(&particles.kind) {
        if *k == Kind::Fluid {
            v[0] = speed;
        }
    }
    setup
}
