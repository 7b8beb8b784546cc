//! An exact radiation problem for the whole force chain (body particles, pair forces,
//! projection, static-force removal, Fourier analysis): the floor of a layer of water,
//! periodic in x and y, heaves as a rigid body. The layer cannot deform (it is bounded
//! only by the floor and its free surface), so it moves with the floor: the generalised
//! force is −M q̈ exactly, added mass = the layer's mass per unit floor area, no damping.

use coupling::ForcedMotion;
use coupling::fourier::estimate;
use fluid_sph::setup::{add_boundary_points, add_points, lattice};
use fluid_sph::{
    Axis, Constants, DomainCondition, Kind, Kinematics, LinearBody, Particles, Prescribed,
    SchemeSpec, Setup, Simulation,
};

#[test]
fn a_heaving_floor_carries_its_layer_as_added_mass_without_damping() {
    let (dx, depth, lx) = (0.25, 2.0, 2.0);
    let (omega, za) = (2.5, 0.1);
    let scheme = SchemeSpec::with_dx(dx);
    let c = Constants::new(&scheme, depth);
    let mut parts = Particles::default();
    let fluid = lattice([0.0, 0.0, 0.0], [lx, dx, depth], dx);
    add_points(&mut parts, &fluid, Kind::Fluid, &c, 9.81, depth);
    let floor = lattice([0.0, 0.0, -2.0 * dx], [lx, dx, 0.0], dx);
    let ghosts: Vec<[f64; 3]> = floor.iter().map(|p| [0.0, 0.0, -2.0 * p[2]]).collect();
    let first = parts.len();
    add_boundary_points(&mut parts, &floor, &ghosts, Kind::Body, &c, 9.81, depth);
    for (k, i) in (first..parts.len()).enumerate() {
        parts.body[i] = k as u32;
    }
    let n = floor.len();
    let periodic = |axis, max| DomainCondition::Periodic {
        axis,
        min: 0.0,
        max,
    };
    let setup = Setup {
        scheme,
        particles: parts,
        water_depth: depth,
        conditions: vec![periodic(Axis::X, lx), periodic(Axis::Y, dx)],
        damping: vec![],
        body: LinearBody {
            reference: floor.clone(),
            motion: vec![vec![[0.0, 0.0, 1.0]; n]],
            projection: vec![vec![[0.0, 0.0, 1.0]; n]],
        },
        domain: None,
    };
    let mut sim = Simulation::new(setup).unwrap();
    let period = 2.0 * std::f64::consts::PI / omega;
    let motion = ForcedMotion {
        amplitude: za,
        omega,
        ramp: period,
        start: 0.0,
    };
    let mut driver = Prescribed(move |t: f64| {
        let (q, qdot) = motion.at(t);
        Kinematics {
            q: vec![q],
            qdot: vec![qdot],
        }
    });
    let area = lx * dx;
    let (mut t, mut f) = (Vec::new(), Vec::new());
    while sim.time() < 6.0 * period {
        let info = sim.step(&mut driver).unwrap();
        t.push(info.time);
        f.push(info.body_forces[0] / area);
    }
    // the weight of the layer is a constant, which the per-window fit removes
    let e = estimate(&t, &f, omega, za, 2.0 * period, 6.0 * period).unwrap();
    let layer_mass = 1000.0 * depth;
    println!(
        "heaving floor: A = {:.1} kg/m² (layer {layer_mass}), B = {:.2} kg/(m² s), B/(ωA) = {:.2e}",
        e.added_mass,
        e.damping,
        e.damping / (omega * e.added_mass)
    );
    assert!(
        (e.added_mass / layer_mass - 1.0).abs() < 0.02,
        "added mass {} against the layer's {layer_mass}",
        e.added_mass
    );
    assert!(
        e.damping.abs() < 0.01 * omega * e.added_mass,
        "damping {} where there is none",
        e.damping
    );
}
