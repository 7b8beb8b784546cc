//! The laminar viscosity term against the analytic decay of a shear wave.
//!
//! In a box periodic in x, y and z, without gravity, the velocity field u_x = U sin(k z)
//! solves the Navier–Stokes equations exactly with U(t) = U₀ exp(−ν k² t); the SPH
//! laminar term must reproduce that rate, and without it (α = 0) the wave must keep
//! its amplitude.

use fluid_sph::setup::{add_points, lattice};
use fluid_sph::{
    AtRest, Axis, DomainCondition, Kind, LinearBody, Particles, SchemeSpec, Setup, Simulation,
};

const SIDE: f64 = 1.0;
const U0: f64 = 0.01;

fn shear_wave(dx: f64, nu: f64) -> Simulation {
    let mut scheme = SchemeSpec::with_dx(dx);
    scheme.gravity = 0.0;
    scheme.sound_speed = Some(1.0); // Mach 0.01
    scheme.alpha = 0.0;
    scheme.laminar_viscosity = nu;
    let c = fluid_sph::Constants::new(&scheme, SIDE);
    let mut parts = Particles::default();
    let pts = lattice([0.0; 3], [SIDE, 4.0 * dx, SIDE], dx);
    add_points(&mut parts, &pts, Kind::Fluid, &c, 0.0, 0.0);
    let k = 2.0 * std::f64::consts::PI / SIDE;
    for i in 0..parts.len() {
        parts.vel[i][0] = U0 * (k * parts.pos[i][2]).sin();
    }
    let periodic = |axis, max| DomainCondition::Periodic {
        axis,
        min: 0.0,
        max,
    };
    Simulation::new(Setup {
        scheme,
        particles: parts,
        water_depth: SIDE,
        conditions: vec![
            periodic(Axis::X, SIDE),
            periodic(Axis::Y, 4.0 * dx),
            periodic(Axis::Z, SIDE),
        ],
        damping: vec![],
        body: LinearBody::default(),
        domain: None,
    })
    .unwrap()
}

/// The wave's amplitude: the projection 2⟨u_x sin kz⟩ over the particles.
fn amplitude(sim: &Simulation) -> f64 {
    let p = sim.particles();
    let k = 2.0 * std::f64::consts::PI / SIDE;
    let s: f64 = (0..p.len())
        .map(|i| p.vel[i][0] * (k * p.pos[i][2]).sin())
        .sum();
    2.0 * s / p.len() as f64
}

/// Runs to time t and gives the measured decay rate −ln(U/U₀)/t.
fn decay_rate(dx: f64, nu: f64, t: f64) -> f64 {
    let mut sim = shear_wave(dx, nu);
    let a0 = amplitude(&sim);
    let mut drv = AtRest(0);
    while sim.time() < t {
        sim.step(&mut drv).unwrap();
    }
    (a0 / amplitude(&sim)).ln() / sim.time()
}

#[test]
fn a_shear_wave_decays_at_the_viscous_rate() {
    let k = 2.0 * std::f64::consts::PI / SIDE;
    let nu = 0.01;
    let exact = nu * k * k; // 0.395 /s
    let rate = decay_rate(0.05, nu, 1.5);
    let err = (rate - exact) / exact;
    eprintln!("ν = {nu}: decay rate {rate:.4}/s, analytic ν k² = {exact:.4}/s ({err:+.2e})");
    assert!(err.abs() < 0.05, "rate {rate} vs {exact}");
    // the term is linear in ν
    let rate2 = decay_rate(0.05, 2.0 * nu, 1.5);
    let err2 = (rate2 - 2.0 * exact) / (2.0 * exact);
    eprintln!("ν = {}: decay rate {rate2:.4}/s ({err2:+.2e})", 2.0 * nu);
    assert!((err2 - err).abs() < 1e-3, "rate {rate2} vs {}", 2.0 * exact);
    // the discretisation error (−4 % at dx = 0.05, h = 1.3 dx, k h = 0.41) falls with
    // the spacing
    let fine = decay_rate(0.025, nu, 1.5);
    let err_fine = (fine - exact) / exact;
    eprintln!("dx = 0.025: decay rate {fine:.4}/s ({err_fine:+.2e})");
    assert!(err_fine.abs() < err.abs(), "{err_fine} vs {err}");
    // without it (and without α) the scheme keeps the wave
    let inviscid = decay_rate(0.05, 0.0, 1.5);
    eprintln!("ν = 0: decay rate {inviscid:.2e}/s");
    assert!(inviscid.abs() < 0.05 * exact, "inviscid rate {inviscid}");
}

/// Runs to time t integrating the measured dissipation; gives the change of the fluid's
/// energy and the dissipated energy over the run, and the first instant's dissipation.
fn energy_balance(
    sim: &mut Simulation,
    t: f64,
) -> (f64, f64, fluid_sph::Dissipation, fluid_sph::FluidEnergy) {
    let mut drv = AtRest(0);
    let e0 = sim.fluid_energy();
    let first = sim.dissipation().unwrap();
    let (mut lost, mut before) = (0.0, first.total());
    while sim.time() < t {
        let info = sim.step(&mut drv).unwrap();
        let now = sim.dissipation().unwrap().total();
        lost += 0.5 * (before + now) * info.dt;
        before = now;
    }
    (sim.fluid_energy().total() - e0.total(), lost, first, e0)
}

#[test]
fn the_measured_dissipation_is_the_energy_the_fluid_loses() {
    let k = 2.0 * std::f64::consts::PI / SIDE;
    // laminar viscosity alone: its power against the analytic 2 ν k² E_k, and the
    // kinetic energy lost over 0.5 s against the integrated power
    let nu = 0.01;
    let mut sim = shear_wave(0.05, nu);
    let (change, lost, first, e0) = energy_balance(&mut sim, 0.5);
    let analytic = 2.0 * nu * k * k * e0.kinetic;
    let err = (first.laminar_viscosity - analytic) / analytic;
    eprintln!(
        "laminar: power {:.4e} W, analytic {analytic:.4e} W ({err:+.2e}); energy change \
         {change:.4e} J, dissipated {lost:.4e} J",
        first.laminar_viscosity
    );
    assert!(err.abs() < 0.05, "{err}");
    assert_eq!(first.artificial_viscosity, 0.0);
    assert!(((change + lost) / lost).abs() < 0.02, "{change} vs {lost}");
    // artificial viscosity and density diffusion on as well: the balance still holds
    let mut sim = shear_wave(0.05, nu);
    sim.scheme.alpha = 0.1;
    sim.scheme.density_diffusion = fluid_sph::DensityDiffusion::Molteni;
    let (change, lost, first, _) = energy_balance(&mut sim, 0.5);
    eprintln!(
        "α = 0.1 + laminar + Molteni: {first:?}; energy change {change:.4e} J, dissipated \
         {lost:.4e} J"
    );
    // α h c₀ / 8 is 8 % of ν here, and Monaghan's term acts on approaching pairs only
    assert!(first.artificial_viscosity > 0.01 * first.laminar_viscosity);
    assert!(((change + lost) / lost).abs() < 0.02, "{change} vs {lost}");
}

#[test]
fn a_negative_viscosity_is_refused_naming_the_key() {
    let mut scheme = SchemeSpec::with_dx(0.1);
    scheme.laminar_viscosity = -1e-6;
    let err = scheme.validate().unwrap_err().to_string();
    assert!(err.contains("fluid.laminar_viscosity"), "{err}");
}
