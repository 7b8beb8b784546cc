//! The boundary particles' compression power (`Dissipation::wall_compression`): with
//! DBC, whose wall densities are integrated by the continuity rate the fluid gives
//! them, it is the rate of the walls' elastic energy, and with it the fluid's energy
//! balance closes; without it the balance would miss what the walls store.

mod common;

use fluid_sph::cases::{HydrostaticTank, Layout};
use fluid_sph::{AtRest, Kind, Simulation};

/// Σ m e(ρ) over the wall particles.
fn wall_elastic_energy(sim: &Simulation) -> f64 {
    let p = sim.particles();
    (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Wall)
        .map(|i| p.mass[i] * sim.constants.eos.elastic_energy(p.rho[i]))
        .sum()
}

#[test]
fn with_dbc_the_walls_compression_power_is_their_elastic_energy_rate() {
    // Adami's tank, coarse, at full gravity from the start, its water sent sideways
    // against a wall so that fluid and walls exchange energy
    let tank = HydrostaticTank::adami(0.05);
    assert_eq!(tank.layout, Layout::Plane);
    let setup = common::adami_tank_sent_along_x(tank.dx, 0.1, |scheme| {
        // the floor at ρ₀ would change wall densities outside the continuity equation
        scheme.boundary_density_floor = false;
    });
    let mut sim = Simulation::new(setup).unwrap();
    let kinetic0 = sim.particles().fluid_kinetic_energy();
    let mut drv = AtRest(0);
    let (e0, w0) = (sim.fluid_energy().total(), wall_elastic_energy(&sim));
    let first = sim.dissipation().unwrap();
    let (mut lost, mut stored) = (0.0, 0.0);
    let (mut before_lost, mut before_stored) = (first.total(), first.wall_compression);
    assert_eq!(first.body_compression, 0.0, "there is no body");
    while sim.time() < 0.5 {
        let info = sim.step(&mut drv).unwrap();
        let now = sim.dissipation().unwrap();
        lost += 0.5 * (before_lost + now.total()) * info.dt;
        stored += 0.5 * (before_stored + now.wall_compression) * info.dt;
        before_lost = now.total();
        before_stored = now.wall_compression;
    }
    let change = sim.fluid_energy().total() - e0;
    let walls = wall_elastic_energy(&sim) - w0;
    eprintln!(
        "fluid energy change {change:.4e} J, dissipated {lost:.4e} J, into the walls' \
         compression {stored:.4e} J, the walls' elastic energy change {walls:.4e} J \
         (initial kinetic energy {kinetic0:.3e} J)"
    );
    // the walls take a part of the energy worth measuring
    assert!(stored.abs() > 0.02 * kinetic0, "{stored} of {kinetic0}");
    // what the compression power integrates to is what the walls stored
    assert!(
        (stored - walls).abs() < 0.03 * stored.abs(),
        "{stored} vs {walls}"
    );
    // and with it the fluid's balance closes
    assert!(
        (change + lost + stored).abs() < 0.03 * kinetic0,
        "{change} + {lost} + {stored}"
    );
}
