//! Prescribed harmonic motion of one generalised coordinate (§2.5, eq. 17):
//! q(t) = q_a r(τ) sin ωτ with τ = t − t_s, a smooth ramp r(τ) = ½(1 − cos(π τ/T_r))
//! over the first T_r, and q̇ its exact derivative, so body positions follow the motion
//! exactly. Before t_s the body is held at rest while the fluid settles around it.

use fluid_sph::{BodyDriver, Kinematics};

/// Forced oscillation of a single coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcedMotion {
    /// Amplitude q_a.
    pub amplitude: f64,
    /// Frequency ω (rad/s).
    pub omega: f64,
    /// Ramp duration T_r (s); 0 for none.
    pub ramp: f64,
    /// Start of the motion t_s (s): the body is at rest before it.
    pub start: f64,
}

impl ForcedMotion {
    /// Ramp factor and its derivative.
    fn ramp_at(&self, t: f64) -> (f64, f64) {
        if self.ramp <= 0.0 || t >= self.ramp {
            return (1.0, 0.0);
        }
        let s = std::f64::consts::PI * t.max(0.0) / self.ramp;
        (
            0.5 * (1.0 - s.cos()),
            0.5 * std::f64::consts::PI / self.ramp * s.sin(),
        )
    }

    /// q(t) and q̇(t).
    pub fn at(&self, t: f64) -> (f64, f64) {
        let t = t - self.start;
        if t <= 0.0 {
            return (0.0, 0.0);
        }
        let (r, dr) = self.ramp_at(t);
        let (s, c) = (self.omega * t).sin_cos();
        (
            self.amplitude * r * s,
            self.amplitude * (dr * s + r * self.omega * c),
        )
    }

    fn kinematics(&self, t: f64) -> Kinematics {
        let (q, qd) = self.at(t);
        Kinematics {
            q: vec![q],
            qdot: vec![qd],
        }
    }
}

impl BodyDriver for ForcedMotion {
    fn start(&mut self, t: f64) -> Kinematics {
        self.kinematics(t)
    }
    fn half_step(&mut self, t: f64, dt: f64, _f: &[f64]) -> Kinematics {
        self.kinematics(t + 0.5 * dt)
    }
    fn full_step(&mut self, t: f64, dt: f64, _f: &[f64]) -> Kinematics {
        self.kinematics(t + dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_is_the_derivative_and_the_ramp_is_smooth() {
        let m = ForcedMotion {
            amplitude: 0.2,
            omega: 1.7,
            ramp: 7.0,
            start: 0.0,
        };
        for t in [0.0, 0.3, 3.5, 6.99, 7.01, 12.0] {
            let h = 1e-6;
            let fd = (m.at(t + h).0 - m.at((t - h).max(0.0)).0) / (t + h - (t - h).max(0.0));
            assert!((fd - m.at(t).1).abs() < 1e-7, "t = {t}");
        }
        assert_eq!(m.at(0.0), (0.0, 0.0));
        let late = m.at(20.0);
        assert!((late.0 - 0.2 * (1.7f64 * 20.0).sin()).abs() < 1e-15);
    }

    #[test]
    fn the_body_rests_until_the_start_and_then_moves_as_if_started_at_zero() {
        let m = ForcedMotion {
            amplitude: 0.5,
            omega: 2.0,
            ramp: 3.0,
            start: 4.0,
        };
        let m0 = ForcedMotion { start: 0.0, ..m };
        assert_eq!(m.at(1.0), (0.0, 0.0));
        assert_eq!(m.at(4.0), (0.0, 0.0));
        for t in [4.5, 6.0, 9.0] {
            let (a, b) = (m.at(t), m0.at(t - 4.0));
            assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "t = {t}"
            );
        }
    }
}
