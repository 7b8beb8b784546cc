//! `fluid.settling` (`Settling`): while t < its time every fluid velocity is relaxed by
//! exp(−rate·dt) over each step, walls and body untouched; from then on the step is the
//! plain one.

mod common;

use fluid_sph::{AtRest, Kind, Settling, Simulation};

/// Adami's tank with its water sent sideways, so that every fluid particle has a
/// velocity to relax.
fn moving_tank(settling: Option<Settling>) -> fluid_sph::Setup {
    common::adami_tank_sent_along_x(0.05, 0.1, |scheme| scheme.settling = settling)
}

/// A simulation of `setup`'s scheme started from `from`'s state.
fn continued(setup: fluid_sph::Setup, from: &Simulation) -> Simulation {
    let mut sim = Simulation::new(setup).unwrap();
    sim.restore(from.particles().clone(), from.time(), from.steps())
        .unwrap();
    sim
}

#[test]
fn settling_relaxes_the_fluid_until_its_time_and_not_after() {
    let rate = 5.0;
    let mut plain = Simulation::new(moving_tank(None)).unwrap();
    let dt = plain.step(&mut AtRest(0)).unwrap().dt;
    // ends within the second step: the first two steps are damped, the third is not
    let settling = Settling {
        time: 1.5 * dt,
        rate,
    };
    let mut settled = Simulation::new(moving_tank(Some(settling))).unwrap();
    assert_eq!(settled.step(&mut AtRest(0)).unwrap().dt, dt);
    let (a, b) = (plain.particles(), settled.particles());
    assert_eq!(a.pos, b.pos, "the damping follows the step's positions");
    let factor = (-rate * dt).exp();
    let mut fluid = 0;
    for i in 0..a.len() {
        for c in 0..3 {
            let expected = if a.kind[i] == Kind::Fluid {
                a.vel[i][c] * factor
            } else {
                a.vel[i][c]
            };
            assert!(
                (b.vel[i][c] - expected).abs() <= 1e-12 * a.vel[i][c].abs().max(1e-6),
                "particle {i} ({:?}): {} against {expected}",
                a.kind[i],
                b.vel[i][c]
            );
        }
        fluid += usize::from(a.kind[i] == Kind::Fluid && a.vel[i][0].abs() > 1e-3);
    }
    assert!(fluid > 100, "{fluid} moving fluid particles");
    // the second step starts before the settling's end and is damped: it differs from
    // the same step without settling
    let mut undamped = continued(moving_tank(None), &settled);
    settled.step(&mut AtRest(0)).unwrap();
    undamped.step(&mut AtRest(0)).unwrap();
    assert_ne!(settled.particles().vel, undamped.particles().vel);
    // the third starts after it and is the plain step, to the bit
    let mut undamped = continued(moving_tank(None), &settled);
    assert!(settled.time() >= settling.time);
    settled.step(&mut AtRest(0)).unwrap();
    undamped.step(&mut AtRest(0)).unwrap();
    assert_eq!(settled.particles(), undamped.particles());
}

#[test]
fn a_settling_without_a_positive_time_or_rate_is_refused_naming_the_key() {
    for (settling, key) in [
        (
            Settling {
                time: 0.0,
                rate: 2.0,
            },
            "fluid.settling.time",
        ),
        (
            Settling {
                time: 1.0,
                rate: -2.0,
            },
            "fluid.settling.rate",
        ),
        (
            Settling {
                time: 1.0,
                rate: f64::NAN,
            },
            "fluid.settling.rate",
        ),
    ] {
        let err = Simulation::new(moving_tank(Some(settling)))
            .err()
            .expect("refused")
            .to_string();
        assert!(err.contains(key), "{err}");
    }
}
