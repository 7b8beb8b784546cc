//! What a run will cost before it starts: its time step and step count from the scheme
//! (eqs. 13–14), its memory, and its wall-clock time from the particle-steps it takes
//! and the rate this machine measures for the same scheme in the same space.
//!
//! The rate is measured, not quoted: [`MeasuredRate::measure`] times a few steps of a
//! small still tank with the run's own scheme (kernel size, boundary model, diffusion,
//! shifting, backend) in the run's space (native 2-D, periodic slab or 3-D), on the
//! threads the caller has. A particle's cost is set by its neighbour count, which the
//! scheme and the space fix, so the small tank's rate per particle-step carries over to
//! a large one of the same scheme; what it leaves out is the share of boundary
//! particles and of a moving body's work, which differs from tank to tank.

use std::time::{Duration, Instant};

use crate::SphError;
use crate::body::AtRest;
use crate::cases::{HydrostaticTank, Layout};
use crate::scheme::SchemeSpec;
use crate::simulation::Simulation;

/// Where a run's fluid lives, for its cost: the neighbour count of a particle is about
/// π(2h)²/dx² in the plane and (4/3)π(2h)³/dx³ in 3-D and in a one-layer periodic
/// slab, whose images fill the third dimension.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Space {
    /// A 3-D tank.
    ThreeD,
    /// A quasi-2-D periodic slab (3-D kernel, images across y).
    Slab,
    /// Native 2-D (the x–z plane).
    Plane,
}

impl Space {
    /// Words for a report.
    pub fn describe(self) -> &'static str {
        match self {
            Space::ThreeD => "3-D",
            Space::Slab => "periodic slab",
            Space::Plane => "native 2-D",
        }
    }

    /// The calibration tank of this space: 4,608 fluid particles, 96 × 48 spacings in
    /// the plane and the slab, 24 × 12 × 16 in 3-D (half a 24-spacing width behind a
    /// symmetry plane, as the barge tanks are).
    fn tank(self, scheme: &SchemeSpec) -> HydrostaticTank {
        let dx = scheme.dx;
        let (width, depth, layout) = match self {
            Space::Plane => (96.0 * dx, 48.0 * dx, Layout::Plane),
            Space::Slab => (96.0 * dx, 48.0 * dx, Layout::Slab { layers: 1 }),
            Space::ThreeD => (
                24.0 * dx,
                16.0 * dx,
                Layout::ThreeD {
                    width: 24.0 * dx,
                    half: true,
                },
            ),
        };
        HydrostaticTank {
            width,
            depth,
            dx,
            gravity: scheme.gravity,
            ramp: 0.0,
            layout,
        }
    }
}

/// Particle-steps per second of a scheme in a space on this machine, as measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredRate {
    /// Particles (fluid and boundary) times steps, over the timed seconds.
    pub particle_steps_per_second: f64,
    /// Particles of the calibration tank.
    pub particles: usize,
    /// Steps timed.
    pub steps: u64,
    /// Worker threads it ran on.
    pub threads: usize,
    /// The space it was measured in.
    pub space: Space,
}

impl MeasuredRate {
    /// Times a still tank of [`Space`]'s calibration size with `scheme` (its gravity
    /// ramp and settling left out: the tank starts hydrostatic) for about `budget` of
    /// wall-clock time after two untimed steps that build the buffers, and at least
    /// five steps.
    pub fn measure(scheme: &SchemeSpec, space: Space, budget: Duration) -> Result<Self, SphError> {
        let scheme = SchemeSpec {
            gravity_ramp: None,
            settling: None,
            ..scheme.clone()
        };
        let setup = space.tank(&scheme).setup(scheme.clone());
        let particles = setup.particles.len();
        let mut sim = Simulation::new(setup)?;
        let mut driver = AtRest(0);
        sim.advance(2, &mut driver)?;
        let start = Instant::now();
        let mut steps = 0u64;
        while steps < 5 || start.elapsed() < budget {
            sim.step(&mut driver)?;
            steps += 1;
        }
        let seconds = start.elapsed().as_secs_f64().max(1e-9);
        Ok(Self {
            particle_steps_per_second: particles as f64 * steps as f64 / seconds,
            particles,
            steps,
            threads: rayon::current_num_threads(),
            space,
        })
    }

    /// One line for a report.
    pub fn describe(&self) -> String {
        format!(
            "{:.2e} particle-steps/s in {} on {} thread{} (measured on a {}-particle still tank of the same scheme, {} steps)",
            self.particle_steps_per_second,
            self.space.describe(),
            self.threads,
            if self.threads == 1 { "" } else { "s" },
            self.particles,
            self.steps
        )
    }
}

/// What a run will take: speed of sound, time step, steps, memory and wall-clock time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunEstimate {
    /// c₀ for the water depth (m/s).
    pub c0: f64,
    /// The acoustic time step (eq. 13, with 3 % for the speeds a run reaches), or the
    /// viscous one when a laminar viscosity is set and smaller, or the fixed step (s).
    pub dt: f64,
    /// Steps over the run.
    pub steps: f64,
    /// Host memory (bytes): [`crate::memory::BYTES_PER_PARTICLE`] a particle.
    pub memory: f64,
    /// Wall-clock time (s): the run's particle-steps at the measured rate; none where
    /// no rate could be measured.
    pub seconds: Option<f64>,
}

impl RunEstimate {
    /// The estimate for `particles` particles in water `depth` deep over `duration`
    /// simulated seconds, at `rate` (no run time without one).
    pub fn new(
        scheme: &SchemeSpec,
        depth: f64,
        particles: usize,
        duration: f64,
        rate: Option<&MeasuredRate>,
    ) -> Self {
        let h = scheme.h_coefficient * scheme.dx;
        let c0 = scheme.speed_of_sound(depth);
        let viscous = scheme.viscous_time_step_limit(h).unwrap_or(f64::MAX);
        let dt = scheme
            .fixed_dt
            .unwrap_or((scheme.rest_time_step(depth) / 1.03).min(viscous));
        let steps = duration / dt;
        Self {
            c0,
            dt,
            steps,
            memory: crate::memory::needed(particles as f64),
            seconds: rate.map(|r| particles as f64 * steps / r.particle_steps_per_second),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Dimensions;

    /// The calibration tank of each space has the space's dimensions and its 4,608
    /// fluid particles, and a measurement over it gives a finite positive rate over at
    /// least five steps.
    #[test]
    fn each_space_measures_a_rate_on_its_own_tank() {
        for (space, dims) in [
            (Space::Plane, Dimensions::Two),
            (Space::Slab, Dimensions::Three),
            (Space::ThreeD, Dimensions::Three),
        ] {
            let scheme = SchemeSpec {
                h_coefficient: 2.0,
                ..SchemeSpec::with_dx(0.1)
            };
            let setup = space.tank(&scheme).setup(scheme.clone());
            assert_eq!(setup.scheme.dimensions(), dims, "{space:?}");
            let fluid = setup
                .particles
                .kind
                .iter()
                .filter(|k| **k == crate::Kind::Fluid)
                .count();
            assert_eq!(fluid, 4_608, "{space:?}");
            let rate = MeasuredRate::measure(&scheme, space, Duration::from_millis(20))
                .expect("a still tank runs");
            assert!(
                rate.particle_steps_per_second.is_finite() && rate.particle_steps_per_second > 0.0,
                "{rate:?}"
            );
            assert!(rate.steps >= 5 && rate.particles > fluid, "{rate:?}");
        }
    }

    /// The estimate is the run's particle-steps over the rate, with the acoustic step
    /// of eq. 13: twice the particles or twice the duration take twice as long, and a
    /// laminar viscosity whose limit is below the acoustic step sets the step.
    #[test]
    fn the_estimate_is_particle_steps_over_the_rate() {
        let rate = MeasuredRate {
            particle_steps_per_second: 1e6,
            particles: 1,
            steps: 1,
            threads: 1,
            space: Space::Plane,
        };
        let scheme = SchemeSpec::with_dx(0.25);
        let e = RunEstimate::new(&scheme, 4.0, 10_000, 20.0, Some(&rate));
        let seconds = e.seconds.unwrap();
        let h = scheme.h_coefficient * 0.25;
        let c0 = scheme.coef_sound * (scheme.gravity * 4.0).sqrt();
        assert!((e.c0 / c0 - 1.0).abs() < 1e-12);
        assert!((e.dt / (scheme.cfl * h / (1.03 * c0)) - 1.0).abs() < 1e-12);
        assert!((seconds - 10_000.0 * 20.0 / e.dt / 1e6).abs() < 1e-9 * seconds);
        let twice = RunEstimate::new(&scheme, 4.0, 20_000, 20.0, Some(&rate));
        assert!((twice.seconds.unwrap() / seconds - 2.0).abs() < 1e-12);
        let longer = RunEstimate::new(&scheme, 4.0, 10_000, 40.0, Some(&rate));
        assert!((longer.seconds.unwrap() / seconds - 2.0).abs() < 1e-12);
        let unmeasured = RunEstimate::new(&scheme, 4.0, 10_000, 20.0, None);
        assert_eq!((unmeasured.seconds, unmeasured.dt), (None, e.dt));
        let viscous = SchemeSpec {
            laminar_viscosity: 100.0,
            ..scheme
        };
        let v = RunEstimate::new(&viscous, 4.0, 10_000, 20.0, Some(&rate));
        assert!((v.dt - 0.125 * h * h / 100.0).abs() < 1e-15 && v.dt < e.dt);
    }
}
