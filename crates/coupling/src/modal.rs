//! Two-way modal coupling: the body moves in response to the fluid through its modal
//! equations
//!
//!   m_r q̈_r + c_r q̇_r + k_r q_r = F_r(t) + G_r + E_r(t),
//!
//! with generalised mass m_r and stiffness k_r from the beam model (k_r = 0 for rigid
//! modes: their restoring comes from the fluid), c_r = 2 ζ_r √(k_r m_r) from a
//! structural damping ratio, F_r the projected fluid force, G_r the generalised weight
//! and E_r an optional harmonic generalised force.
//!
//! # Time integration
//! The fluid's symplectic step evaluates forces at t (predictor) and at t + dt/2
//! (corrector). The structure follows the same pattern:
//!
//! * predictor: q_{n+½} = q_n + ½dt q̇_n, q̇_{n+½} = q̇_n + ½dt q̈(F_n), explicit;
//! * corrector: the average-acceleration (trapezoidal) rule with the force at t + dt/2,
//!   q_{n+1} = q_n + dt (q̇_n + q̇_{n+1})/2 and
//!
//! ```text
//! (m + m_a)(q̇_{n+1} − q̇_n)/dt = F_{n+½} + G + E + m_a q̈_{n−½}
//!                               − c (q̇_n + q̇_{n+1})/2 − k (q_n + q_{n+1})/2.
//! ```
//!
//! The structural terms (k, c) are implicit, so a stiff, light structure is stable at
//! any step (the trapezoidal rule conserves the energy of a free oscillator exactly
//! and errs in frequency by (ω dt)²/12), while the fluid force is explicit, as in any
//! partitioned scheme. That makes light bodies in heavy fluid prone to the added-mass
//! instability: the fluid's reaction to an acceleration arrives a step late and, when
//! the added mass exceeds the body's, over-corrects it, so the acceleration flips sign
//! every step with growing amplitude. An optional added-mass estimate m_a (per mode,
//! e.g. from a radiation run) moves part of the fluid inertia to the left side and
//! subtracts it, lagged, on the right — exact at steady state, stabilising in the
//! transient. The integrator watches for the sign-flipping growth and stops with an
//! [`CouplingError::Analysis`] naming the mode, rather than blowing up.

use fluid_sph::{BodyDriver, Kinematics};
use serde::{Deserialize, Serialize};

use crate::CouplingError;
use crate::rest_force::RestForce;

/// A harmonic generalised force E(t) = amplitude · sin(ω t).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicForce {
    /// Amplitude (N for heave, N m for pitch with bow normalisation …).
    pub amplitude: f64,
    /// Frequency (rad/s).
    pub omega: f64,
}

/// One generalised coordinate of the structure.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalDof {
    /// Mode name.
    pub name: String,
    /// Generalised mass m_r.
    pub mass: f64,
    /// Generalised stiffness k_r (0 for rigid modes).
    pub stiffness: f64,
    /// Viscous damping c_r.
    pub damping: f64,
    /// Generalised weight G_r.
    pub weight: f64,
    /// Added-mass estimate m_a for the stabilisation (0: none).
    pub added_mass_estimate: f64,
    /// External harmonic force.
    pub forcing: Option<HarmonicForce>,
    /// Held at its initial value (q̇ = 0) instead of integrated.
    pub held: bool,
    /// Released initial value q_r(0).
    pub initial_q: f64,
    /// Initial velocity q̇_r(0).
    pub initial_qdot: f64,
}

impl ModalDof {
    /// Damping from a ratio ζ of critical: c = 2 ζ √(k m).
    pub fn damping_from_ratio(mass: f64, stiffness: f64, ratio: f64) -> f64 {
        2.0 * ratio * (stiffness * mass).max(0.0).sqrt()
    }

    fn external(&self, t: f64) -> f64 {
        self.forcing
            .map_or(0.0, |f| f.amplitude * (f.omega * t).sin())
    }
}

/// Steps of alternating, growing acceleration after which the run is stopped.
const FLIP_LIMIT: usize = 24;

/// The structure's state and its integrator; a [`BodyDriver`] for two-way runs.
#[derive(Debug, Clone)]
pub struct ModalStructure {
    /// The coordinates, in the order of the body's motion and projection fields.
    pub dofs: Vec<ModalDof>,
    /// Factor from the simulated body's forces to the whole body's (2 for a half
    /// domain with a symmetry plane).
    pub force_scale: f64,
    q: Vec<f64>,
    qdot: Vec<f64>,
    accel: Vec<f64>,
    flips: Vec<usize>,
    last_force: Vec<f64>,
    failure: Option<String>,
    work: Work,
    release: f64,
    released: bool,
    rest: Option<RestForce>,
}

/// Work done on the structure since the start, summed over the modes (J): by the
/// fluid, by gravity and the external forces, and dissipated by structural damping.
/// With the trapezoidal corrector, energy(t) − energy(0) = fluid + weight + external
/// − damping + added-mass correction exactly, up to round-off.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Work {
    /// ∫ F q̇ dt.
    pub fluid: f64,
    /// ∫ G q̇ dt.
    pub weight: f64,
    /// ∫ E q̇ dt.
    pub external: f64,
    /// ∫ c q̇² dt.
    pub damping: f64,
    /// ∫ m_a (q̈_{n−1} − q̈_n) q̇ dt, the work of the stabilisation's lagged term
    /// (small when the acceleration varies slowly).
    pub added_mass_correction: f64,
}

impl ModalStructure {
    /// A structure at its initial conditions; fails on a non-positive mass.
    pub fn new(dofs: Vec<ModalDof>, force_scale: f64) -> Result<Self, CouplingError> {
        for d in &dofs {
            if !(d.mass.is_finite() && d.mass > 0.0) {
                return Err(CouplingError::invalid(
                    format!("coupled.{}", d.name),
                    format!("generalised mass must be positive (got {})", d.mass),
                ));
            }
            if !(d.stiffness.is_finite() && d.stiffness >= 0.0 && d.damping >= 0.0) {
                return Err(CouplingError::invalid(
                    format!("coupled.{}", d.name),
                    "stiffness and damping must be ≥ 0",
                ));
            }
            if !(d.added_mass_estimate.is_finite() && d.added_mass_estimate >= 0.0) {
                return Err(CouplingError::invalid(
                    format!("coupled.{}.added_mass_estimate", d.name),
                    format!("must be ≥ 0 (got {})", d.added_mass_estimate),
                ));
            }
        }
        let n = dofs.len();
        let mut s = Self {
            q: vec![0.0; n],
            qdot: vec![0.0; n],
            accel: vec![0.0; n],
            flips: vec![0; n],
            last_force: vec![0.0; n],
            failure: None,
            work: Work::default(),
            release: 0.0,
            released: false,
            dofs,
            force_scale,
            rest: None,
        };
        s.release_now();
        Ok(s)
    }

    /// Holds every mode at rest at q = 0 until `time`, so the fluid settles around the
    /// body, and releases the initial conditions then.
    pub fn with_release_time(mut self, time: f64) -> Self {
        self.release = time.max(0.0);
        if self.release > 0.0 {
            self.released = false;
            self.q.iter_mut().for_each(|q| *q = 0.0);
            self.qdot.iter_mut().for_each(|v| *v = 0.0);
        }
        self
    }

    /// Drives the structure with the fluid force less `rest`'s change since the
    /// release (`coupled.rest_run`: the tank's own transients taken out). The rest
    /// forces are whole-body forces, as [`Self::last_forces`] records them.
    pub fn with_rest_force(mut self, rest: RestForce) -> Self {
        self.rest = Some(rest);
        self
    }

    /// The rest run's change subtracted from mode r's force at time t (0 without a
    /// rest run).
    pub fn rest_force(&self, r: usize, t: f64) -> f64 {
        self.rest.as_ref().map_or(0.0, |rest| rest.at(r, t))
    }

    /// q and q̇ of the initial conditions (a held mode has no velocity).
    fn initial_state(&self) -> (Vec<f64>, Vec<f64>) {
        let q = self.dofs.iter().map(|d| d.initial_q).collect();
        let qdot = self
            .dofs
            .iter()
            .map(|d| if d.held { 0.0 } else { d.initial_qdot })
            .collect();
        (q, qdot)
    }

    fn release_now(&mut self) {
        (self.q, self.qdot) = self.initial_state();
        self.released = true;
    }

    /// Current q and q̇.
    pub fn kinematics(&self) -> Kinematics {
        Kinematics {
            q: self.q.clone(),
            qdot: self.qdot.clone(),
        }
    }

    /// The whole-body fluid forces of the last corrector (before a rest run's change
    /// is taken out).
    pub fn last_forces(&self) -> &[f64] {
        &self.last_force
    }

    /// The last accelerations.
    pub fn accelerations(&self) -> &[f64] {
        &self.accel
    }

    /// Set when the added-mass instability was detected: which mode, when, and what to do.
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    /// Kinetic plus strain energy Σ ½ m q̇² + ½ k q².
    pub fn energy(&self) -> f64 {
        self.energy_of(&self.q, &self.qdot)
    }

    /// The energy of the initial conditions, which the modes have at their release.
    pub fn initial_energy(&self) -> f64 {
        let (q, qdot) = self.initial_state();
        self.energy_of(&q, &qdot)
    }

    fn energy_of(&self, q: &[f64], qdot: &[f64]) -> f64 {
        self.dofs
            .iter()
            .zip(q.iter().zip(qdot))
            .map(|(d, (q, v))| 0.5 * d.mass * v * v + 0.5 * d.stiffness * q * q)
            .sum()
    }

    /// Work done since the start.
    pub fn work(&self) -> Work {
        self.work
    }

    /// The state for a checkpoint: q, q̇, the last q̈ and the work.
    pub fn state(&self) -> (Vec<f64>, Vec<f64>, Vec<f64>, Work) {
        (
            self.q.clone(),
            self.qdot.clone(),
            self.accel.clone(),
            self.work,
        )
    }

    /// Whether the initial conditions have been released.
    pub fn released(&self) -> bool {
        self.released
    }

    /// Replaces the state (a resumed run).
    pub fn set_state(&mut self, q: Vec<f64>, qdot: Vec<f64>, accel: Vec<f64>, work: Work) {
        self.released = self.released || q.iter().chain(&qdot).any(|v| *v != 0.0);
        self.q = q;
        self.qdot = qdot;
        self.accel = accel;
        self.work = work;
    }

    fn fluid_force(&self, forces: &[f64], r: usize) -> f64 {
        forces.get(r).copied().unwrap_or(0.0) * self.force_scale
    }

    /// The force that drives mode r at time t: the fluid's less the rest run's change.
    fn force(&self, forces: &[f64], r: usize, t: f64) -> f64 {
        self.fluid_force(forces, r) - self.rest_force(r, t)
    }

    /// Predictor: q and q̇ at t + dt/2 from the forces at t (no state change).
    fn predict(&self, t: f64, dt: f64, forces: &[f64]) -> Kinematics {
        let mut k = self.kinematics();
        if !self.released {
            return k;
        }
        for (r, d) in self.dofs.iter().enumerate() {
            if d.held {
                continue;
            }
            let rhs = self.force(forces, r, t)
                + d.weight
                + d.external(t)
                + d.added_mass_estimate * self.accel[r]
                - d.damping * self.qdot[r]
                - d.stiffness * self.q[r];
            let a = rhs / (d.mass + d.added_mass_estimate);
            k.q[r] = self.q[r] + 0.5 * dt * self.qdot[r];
            k.qdot[r] = self.qdot[r] + 0.5 * dt * a;
        }
        k
    }

    /// Corrector: advances the state to t + dt with the forces at t + dt/2.
    fn correct(&mut self, t: f64, dt: f64, forces: &[f64]) {
        for r in 0..self.dofs.len() {
            self.last_force[r] = self.fluid_force(forces, r);
            let f = self.force(forces, r, t + 0.5 * dt);
            let d = &self.dofs[r];
            if d.held || !self.released {
                continue;
            }
            let (q0, v0) = (self.q[r], self.qdot[r]);
            let m = d.mass + d.added_mass_estimate;
            let rhs =
                f + d.weight + d.external(t + 0.5 * dt) + d.added_mass_estimate * self.accel[r];
            // (m/dt + c/2 + k dt/4) v1 = m v0/dt + rhs − c v0/2 − k q0 − k dt v0/4
            let lhs = m / dt + 0.5 * d.damping + 0.25 * d.stiffness * dt;
            let v1 = (m * v0 / dt + rhs
                - 0.5 * d.damping * v0
                - d.stiffness * q0
                - 0.25 * d.stiffness * dt * v0)
                / lhs;
            let a = (v1 - v0) / dt;
            // added-mass instability: the acceleration flips sign every step and grows
            let old = self.accel[r];
            if a * old < 0.0 && a.abs() > old.abs() && a.abs() > 1e-9 {
                self.flips[r] += 1;
            } else {
                self.flips[r] = 0;
            }
            if self.flips[r] >= FLIP_LIMIT && self.failure.is_none() {
                self.failure = Some(format!(
                    "added-mass instability in mode {} at t = {:.4} s: its acceleration changed sign and grew for {} consecutive steps (q̈ = {a:.3e}). The fluid's added mass outweighs the generalised mass {:.4e}; give coupled.modes.{}.added_mass_estimate (e.g. A_rr from a radiation run)",
                    d.name,
                    t + dt,
                    FLIP_LIMIT,
                    d.mass,
                    d.name
                ));
            }
            let vm = 0.5 * (v0 + v1) * dt;
            self.work.fluid += f * vm;
            self.work.weight += d.weight * vm;
            self.work.external += d.external(t + 0.5 * dt) * vm;
            self.work.damping += d.damping * 0.5 * (v0 + v1) * vm;
            self.work.added_mass_correction += d.added_mass_estimate * (self.accel[r] - a) * vm;
            self.accel[r] = a;
            self.qdot[r] = v1;
            self.q[r] = q0 + 0.5 * dt * (v0 + v1);
        }
    }
}

impl BodyDriver for ModalStructure {
    fn start(&mut self, t: f64) -> Kinematics {
        if !self.released && t >= self.release {
            self.release_now();
        }
        self.kinematics()
    }
    fn half_step(&mut self, t: f64, dt: f64, forces: &[f64]) -> Kinematics {
        self.predict(t, dt, forces)
    }
    fn full_step(&mut self, t: f64, dt: f64, forces: &[f64]) -> Kinematics {
        self.correct(t, dt, forces);
        self.kinematics()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dof(mass: f64, stiffness: f64) -> ModalDof {
        ModalDof {
            name: "2VB".into(),
            mass,
            stiffness,
            damping: 0.0,
            weight: 0.0,
            added_mass_estimate: 0.0,
            forcing: None,
            held: false,
            initial_q: 0.1,
            initial_qdot: 0.0,
        }
    }

    /// Upward zero crossings of q, linearly interpolated.
    fn crossings(
        s: &mut ModalStructure,
        dt: f64,
        steps: usize,
        force: impl Fn(f64, f64) -> f64,
    ) -> Vec<f64> {
        let mut out = Vec::new();
        let mut t = 0.0;
        for _ in 0..steps {
            let q0 = s.q[0];
            let k = s.start(t);
            let f0 = [force(t, k.q[0])];
            let kh = s.half_step(t, dt, &f0);
            s.full_step(t, dt, &[force(t + 0.5 * dt, kh.q[0])]);
            let q1 = s.q[0];
            if q0 < 0.0 && q1 >= 0.0 {
                out.push(t + dt * q0 / (q0 - q1));
            }
            t += dt;
        }
        out
    }

    #[test]
    fn a_free_mode_oscillates_at_its_natural_frequency_and_keeps_its_energy() {
        let (m, k) = (8.0e6, 2.0e8); // ω = 5 rad/s
        let mut s = ModalStructure::new(vec![dof(m, k)], 1.0).unwrap();
        let e0 = s.energy();
        let dt = 2e-3;
        let z = crossings(&mut s, dt, 20_000, |_, _| 0.0);
        let period = (z[z.len() - 1] - z[0]) / (z.len() - 1) as f64;
        let omega = 2.0 * std::f64::consts::PI / period;
        assert!((omega / 5.0 - 1.0).abs() < 1e-4, "ω = {omega}");
        assert!((s.energy() / e0 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn energy_equals_the_work_done_on_the_structure() {
        let mut d = dof(3.0, 70.0);
        d.damping = 0.4;
        d.added_mass_estimate = 1.5;
        d.weight = -5.0;
        d.forcing = Some(HarmonicForce {
            amplitude: 2.0,
            omega: 4.0,
        });
        let mut s = ModalStructure::new(vec![d], 1.0).unwrap();
        let e0 = s.energy();
        crossings(&mut s, 1e-3, 10_000, |t, q| -3.0 * q + (7.0 * t).cos());
        let w = s.work();
        let balance = w.fluid + w.weight + w.external - w.damping + w.added_mass_correction;
        assert!(w.added_mass_correction != 0.0);
        let scale = w.fluid.abs() + w.external.abs() + w.damping.abs() + e0;
        assert!(((s.energy() - e0) - balance).abs() < 1e-9 * scale);
        assert!(w.damping > 0.0 && w.fluid.abs() > 0.0);
    }

    /// A slow ramp in the fluid force that a rest run recorded as well is not felt: the
    /// structure moves as without it, and the record keeps the fluid force itself.
    #[test]
    fn a_rest_runs_change_is_taken_out_of_the_fluid_force() {
        let (dt, steps) = (1e-3, 8000);
        // a force growing steadily from the release at 1 s on
        let ramp = |t: f64| 50.0 * (t - 1.0);
        let record: Vec<f64> = (0..=steps).map(|i| i as f64 * dt).collect();
        let rest_force: Vec<f64> = record.iter().map(|&t| 7.0 + ramp(t)).collect();
        // the moving average keeps a linear record where its window is whole
        let rest = RestForce::new(&record, &[rest_force], 1.0, 0.2).unwrap();
        let released = |s: ModalStructure| s.with_release_time(1.0);
        let mut plain = released(ModalStructure::new(vec![dof(3.0, 70.0)], 1.0).unwrap());
        let mut corrected =
            released(ModalStructure::new(vec![dof(3.0, 70.0)], 1.0).unwrap()).with_rest_force(rest);
        let mut uncorrected = released(ModalStructure::new(vec![dof(3.0, 70.0)], 1.0).unwrap());
        let n = steps - 200;
        let za = crossings(&mut plain, dt, n, |_, q| -3.0 * q);
        let zb = crossings(&mut corrected, dt, n, |t, q| -3.0 * q + ramp(t));
        crossings(&mut uncorrected, dt, n, |t, q| -3.0 * q + ramp(t));
        assert!(za.len() > 3 && za.len() == zb.len());
        for (a, b) in za.iter().zip(&zb) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        assert!(
            (plain.q[0] - corrected.q[0]).abs() < 1e-9,
            "{} vs {}",
            plain.q[0],
            corrected.q[0]
        );
        // the ramp was there: without the rest force the structure feels it
        assert!((uncorrected.q[0] - plain.q[0]).abs() > 0.5);
        // and the record keeps the fluid force itself
        let t_mid = (n as f64 - 0.5) * dt;
        let fluid = -3.0 * corrected.q[0] + ramp(t_mid);
        assert!((corrected.last_forces()[0] - fluid).abs() < 0.01);
    }

    #[test]
    fn modes_rest_until_the_release_time_then_start_from_their_initial_conditions() {
        let mut d = dof(1.0, 4.0);
        d.initial_qdot = 0.5;
        let mut s = ModalStructure::new(vec![d], 1.0)
            .unwrap()
            .with_release_time(1.0);
        let dt = 0.01;
        let mut t = 0.0;
        while t < 0.995 {
            let k = s.start(t);
            assert_eq!((k.q[0], k.qdot[0]), (0.0, 0.0));
            s.half_step(t, dt, &[3.0]);
            s.full_step(t, dt, &[3.0]);
            t += dt;
        }
        assert!(!s.released());
        let k = s.start(1.0);
        assert!(s.released() && k.q[0] == 0.1 && k.qdot[0] == 0.5);
    }

    #[test]
    fn a_stiff_light_mode_is_stable_at_a_large_step() {
        // ω dt = 20: far beyond any explicit scheme's limit
        let mut s = ModalStructure::new(vec![dof(1.0, 4.0e4)], 1.0).unwrap();
        let e0 = s.energy();
        crossings(&mut s, 0.1, 1000, |_, _| 0.0);
        assert!(s.energy() <= e0 * (1.0 + 1e-9));
    }

    #[test]
    fn damping_and_forcing_give_the_steady_harmonic_response() {
        let (m, k, zeta) = (2.0, 50.0, 0.05);
        let mut d = dof(m, k);
        d.initial_q = 0.0;
        d.damping = ModalDof::damping_from_ratio(m, k, zeta);
        d.forcing = Some(HarmonicForce {
            amplitude: 3.0,
            omega: 3.0,
        });
        let mut s = ModalStructure::new(vec![d], 1.0).unwrap();
        let dt = 1e-3;
        let mut t = 0.0;
        let mut peak: f64 = 0.0;
        for i in 0..200_000 {
            s.start(t);
            s.half_step(t, dt, &[0.0]);
            s.full_step(t, dt, &[0.0]);
            t += dt;
            if i > 150_000 {
                peak = peak.max(s.q[0].abs());
            }
        }
        let c = ModalDof::damping_from_ratio(m, k, zeta);
        let expected = 3.0 / ((k - m * 9.0).powi(2) + (c * 3.0).powi(2)).sqrt();
        assert!((peak / expected - 1.0).abs() < 1e-3, "{peak} vs {expected}");
    }

    #[test]
    fn a_lagged_heavy_added_mass_is_detected_and_the_estimate_cures_it() {
        // the fluid as a pure added mass A = 3 m answering the acceleration of the
        // last step: F = −A q̈_{n−1}, plus a restoring force
        let (m, a_fluid, c) = (1.0, 3.0, 10.0);
        let run = |estimate: f64| {
            let mut d = dof(m, 0.0);
            d.added_mass_estimate = estimate;
            let mut s = ModalStructure::new(vec![d], 1.0).unwrap();
            let dt = 1e-3;
            let mut t = 0.0;
            for _ in 0..5000 {
                let acc = s.accelerations()[0];
                let k = s.start(t);
                s.half_step(t, dt, &[-a_fluid * acc - c * k.q[0]]);
                let acc = s.accelerations()[0];
                let q = s.q[0];
                s.full_step(t, dt, &[-a_fluid * acc - c * q]);
                t += dt;
                if s.failure().is_some() {
                    break;
                }
            }
            s
        };
        let bad = run(0.0);
        let msg = bad.failure().expect("instability detected");
        assert!(
            msg.contains("2VB") && msg.contains("added_mass_estimate"),
            "{msg}"
        );
        let good = run(2.5);
        assert!(good.failure().is_none());
        assert!(good.q[0].abs() <= 0.1 + 1e-9);
    }
}
