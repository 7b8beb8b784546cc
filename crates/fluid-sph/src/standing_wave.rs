//! A linear standing wave in a periodic channel, the measure of how much the scheme
//! damps gravity waves — the waves a forced body radiates.
//!
//! The channel is one wavelength λ long (periodic in x), half a wavelength deep, with
//! a floor: native 2-D, or one particle layer thick and periodic in y (a slab). After the tank has settled at
//! rest, the fluid is given the velocity field of the linear standing wave at its
//! fastest phase (flat surface), u = −a ω sin kx cosh kz / sinh kd,
//! w = a ω cos kx sinh kz / sinh kd (z from the floor), and left to oscillate.
//! The wave's amplitude is followed by projecting the particle velocities onto that
//! field, which sees amplitudes far below a particle spacing. Linear theory gives the
//! period (ω² = g k tanh kd) and, for a fluid of kinematic viscosity ν, the amplitude
//! decay exp(−2νk²t) (Lamb 1932, §348-349), so a decay rate reads as an equivalent
//! viscosity.

use crate::SphError;
use crate::body::{AtRest, LinearBody};
use crate::dimensions::Dimensions;
use crate::ghosts::{Axis, DomainCondition};
use crate::particles::{Kind, Particles};
use crate::scheme::{Constants, SchemeSpec};
use crate::setup::{Faces, add_points, box_walls, lattice};
use crate::simulation::{Setup, Simulation};

/// The standing-wave case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandingWave {
    /// Particle spacing (m).
    pub dx: f64,
    /// Wavelength λ = channel length (m).
    pub wavelength: f64,
    /// Surface amplitude a at the antinodes (m).
    pub amplitude: f64,
    /// Time at rest before the wave is started (s), so the lattice start has settled.
    pub settle: f64,
    /// Native 2-D, or a 3-D periodic slab one layer thick.
    pub dimensions: Dimensions,
}

/// What a standing-wave run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct WaveDecay {
    /// Mean period from the zero crossings of the modal amplitude (s).
    pub period: f64,
    /// Amplitude decay rate: least-squares slope of −ln(peak) over the half-period
    /// peaks after the first (1/s).
    pub rate: f64,
    /// The standard error of that slope, from the scatter of the peaks about the fitted
    /// line (1/s): the acoustic ripples and particle noise on the modal amplitude.
    pub rate_error: f64,
    /// (time, |amplitude|) peak of each half period (s, m).
    pub peaks: Vec<(f64, f64)>,
}

impl StandingWave {
    /// A wave of length `wavelength` and amplitude `amplitude` in native 2-D, started
    /// after one period (at g = 9.81) at rest. The spacing is the one nearest `dx` that fills the wavelength with a whole
    /// number of particles: a lattice that leaves a gap at the periodic seam (0.27 dx for
    /// λ = 9.817, dx = 0.25) more than doubles the wave's damping.
    pub fn new(dx: f64, wavelength: f64, amplitude: f64) -> Self {
        let n = (wavelength / dx).round().max(1.0);
        let mut s = Self {
            dx: wavelength / n,
            wavelength,
            amplitude,
            settle: 0.0,
            dimensions: Dimensions::Two,
        };
        s.settle = s.period(9.81);
        s
    }

    /// Water depth, half a wavelength (tanh kd = 0.996: deep water).
    pub fn depth(&self) -> f64 {
        0.5 * self.wavelength
    }

    /// Wavenumber k = 2π/λ.
    pub fn wavenumber(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.wavelength
    }

    /// Linear-theory frequency, ω² = g k tanh kd.
    pub fn omega(&self, g: f64) -> f64 {
        let k = self.wavenumber();
        (g * k * (k * self.depth()).tanh()).sqrt()
    }

    /// Linear-theory period.
    pub fn period(&self, g: f64) -> f64 {
        2.0 * std::f64::consts::PI / self.omega(g)
    }

    /// The decay rate of linear theory for a fluid of kinematic viscosity ν, 2νk².
    pub fn viscous_rate(&self, nu: f64) -> f64 {
        2.0 * nu * self.wavenumber().powi(2)
    }

    /// The still channel: fluid on a lattice with hydrostatic density, a two-layer
    /// floor, periodic in x (one wavelength) and, as a slab, in y (one layer). The
    /// scheme takes the channel's dimensions whatever it says.
    pub fn setup(&self, mut scheme: SchemeSpec) -> Setup {
        scheme.dimensions = Some(self.dimensions);
        let (dx, lambda, depth) = (self.dx, self.wavelength, self.depth());
        let c = Constants::new(&scheme, depth);
        let g = scheme.gravity;
        let mut parts = Particles::default();
        let fluid = lattice([0.0; 3], [lambda, dx, depth], dx);
        add_points(&mut parts, &fluid, Kind::Fluid, &c, g, depth);
        let floor = box_walls(
            [0.0; 3],
            [lambda, dx, 1.5 * depth],
            dx,
            2,
            Faces([false, false, false, false, true, false]),
        );
        add_points(&mut parts, &floor, Kind::Wall, &c, g, depth);
        let periodic = |axis, max| DomainCondition::Periodic {
            axis,
            min: 0.0,
            max,
        };
        Setup {
            scheme,
            particles: parts,
            water_depth: depth,
            conditions: if self.dimensions.is_planar() {
                vec![periodic(Axis::X, lambda)]
            } else {
                vec![periodic(Axis::X, lambda), periodic(Axis::Y, dx)]
            },
            damping: vec![],
            body: LinearBody::default(),
            domain: None,
        }
    }

    /// The mode's velocity field per unit a ω at a point.
    fn mode(&self, p: [f64; 3]) -> [f64; 2] {
        let k = self.wavenumber();
        let s = (k * self.depth()).sinh();
        let z = p[2].max(0.0);
        [
            -(k * p[0]).sin() * (k * z).cosh() / s,
            (k * p[0]).cos() * (k * z).sinh() / s,
        ]
    }

    /// The surface amplitude the fluid's velocities project onto, a(t) cos(ωt) with
    /// the sign of the phase: (Σ m u·φ / Σ m φ·φ) / ω.
    pub fn modal_amplitude(&self, parts: &Particles, g: f64) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..parts.len() {
            if parts.kind[i] != Kind::Fluid {
                continue;
            }
            let phi = self.mode(parts.pos[i]);
            let v = parts.vel[i];
            num += parts.mass[i] * (v[0] * phi[0] + v[2] * phi[1]);
            den += parts.mass[i] * (phi[0] * phi[0] + phi[1] * phi[1]);
        }
        num / den / self.omega(g)
    }

    /// Settles the channel, starts the wave and runs `periods` linear periods; `each`
    /// sees the simulation after every step with the time since settling began
    /// (progress, output).
    pub fn run(
        &self,
        scheme: SchemeSpec,
        periods: f64,
        mut each: impl FnMut(&Simulation, f64),
    ) -> Result<WaveDecay, SphError> {
        let g = scheme.gravity;
        let setup = self.setup(scheme);
        let mut drv = AtRest(0);
        let mut settle = Simulation::new(setup.clone())?;
        while settle.time() < self.settle {
            settle.step(&mut drv)?;
            each(&settle, settle.time());
        }
        let mut parts = settle.particles().clone();
        let aw = self.amplitude * self.omega(g);
        for i in 0..parts.len() {
            if parts.kind[i] == Kind::Fluid {
                let phi = self.mode(parts.pos[i]);
                parts.vel[i] = [aw * phi[0], 0.0, aw * phi[1]];
            }
        }
        let mut sim = Simulation::new(Setup {
            particles: parts,
            ..setup
        })?;
        let period = self.period(g);
        let end = periods * period;
        let mut peaks = Vec::new();
        let mut crossings = Vec::new();
        let (mut current, mut next) = (0.0f64, 0.5 * period);
        let mut last = (0.0, self.modal_amplitude(sim.particles(), g));
        while sim.time() < end {
            sim.step(&mut drv)?;
            each(&sim, self.settle + sim.time());
            let a = self.modal_amplitude(sim.particles(), g);
            let t = sim.time();
            // a zero crossing, unless acoustic ripples make several of one (within a
            // quarter period of the last, which is kept)
            if a.signum() != last.1.signum() {
                let tc = last.0 + (t - last.0) * last.1 / (last.1 - a);
                if crossings
                    .last()
                    .is_none_or(|&p: &f64| tc - p > 0.25 * period)
                {
                    crossings.push(tc);
                }
            }
            last = (t, a);
            current = current.max(a.abs());
            if t >= next {
                peaks.push((t, current));
                current = 0.0;
                next += 0.5 * period;
            }
        }
        let measured_period = if crossings.len() >= 2 {
            2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
        } else {
            f64::NAN
        };
        let (rate, rate_error) = decay_rate(&peaks);
        Ok(WaveDecay {
            period: measured_period,
            rate,
            rate_error,
            peaks,
        })
    }
}

/// Least-squares slope of −ln(peak) against time over the peaks after the first (the
/// first half period still carries the start), and its standard error
/// √(Σ residual² / ((n − 2) Σ (t − t̄)²)); NaN with fewer than three peaks (the error
/// NaN with fewer than four).
fn decay_rate(peaks: &[(f64, f64)]) -> (f64, f64) {
    if peaks.len() < 3 {
        return (f64::NAN, f64::NAN);
    }
    let pts: Vec<(f64, f64)> = peaks[1..].iter().map(|&(t, a)| (t, a.ln())).collect();
    let n = pts.len() as f64;
    let mt = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let slope = sxy / sxx;
    let residual: f64 = pts
        .iter()
        .map(|p| (p.1 - my - slope * (p.0 - mt)).powi(2))
        .sum();
    let error = if pts.len() > 2 {
        (residual / ((n - 2.0) * sxx)).sqrt()
    } else {
        f64::NAN
    };
    (-slope, error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decay_rate_of_an_exponential_is_recovered() {
        let peaks: Vec<(f64, f64)> = (0..10)
            .map(|i| {
                let t = 0.5 * i as f64;
                (t, 0.05 * (-0.07 * t).exp())
            })
            .collect();
        let (rate, error) = decay_rate(&peaks);
        assert!(
            (rate - 0.07).abs() < 1e-12 && error < 1e-12,
            "{rate} ± {error}"
        );
        assert!(decay_rate(&peaks[..2]).0.is_nan());
        // peaks scattered by ±2 % about the same decay: the rate within its error
        let noisy: Vec<(f64, f64)> = peaks
            .iter()
            .enumerate()
            .map(|(i, &(t, a))| (t, a * if i % 2 == 0 { 1.02 } else { 0.98 }))
            .collect();
        let (rate, error) = decay_rate(&noisy);
        assert!(
            error > 1e-3 && (rate - 0.07).abs() < 3.0 * error,
            "{rate} ± {error}"
        );
    }

    #[test]
    fn linear_theory_numbers() {
        let w = StandingWave::new(0.25, 9.817, 0.05);
        // the spacing fills the wavelength: 9.817/0.25 = 39.27 → 39 particles
        assert!((w.dx * 39.0 - 9.817).abs() < 1e-12, "{}", w.dx);
        // nearly deep water: T a little above √(2πλ/g) (tanh π = 0.9963)
        let deep = (2.0 * std::f64::consts::PI * 9.817 / 9.81).sqrt();
        let t = w.period(9.81);
        assert!(t > deep && (t - deep) / deep < 3e-3, "{t} vs {deep}");
        assert!((w.viscous_rate(0.1) - 0.2 * w.wavenumber().powi(2)).abs() < 1e-15);
        // the mode's vertical velocity at the surface is cos kx (per a ω)
        let phi = w.mode([0.0, 0.0, w.depth()]);
        assert!((phi[1] - 1.0).abs() < 1e-12 && phi[0].abs() < 1e-12);
    }
}
