//! Linear water waves in finite depth: ω² = g k tanh(k d).

/// Wave number k of a wave of frequency ω in depth d, by Newton iteration from the
/// deep-water value (converges for every positive ω and d).
pub fn wave_number(omega: f64, depth: f64, gravity: f64) -> f64 {
    let k_deep = omega * omega / gravity;
    // a start above the root makes Newton monotone for this concave function
    let mut k = k_deep.max(omega / (gravity * depth).sqrt());
    for _ in 0..100 {
        let t = (k * depth).tanh();
        let f = gravity * k * t - omega * omega;
        let df = gravity * t + gravity * k * depth * (1.0 - t * t);
        let dk = f / df;
        k -= dk;
        if dk.abs() < 1e-14 * k {
            break;
        }
    }
    k
}

/// Wavelength 2π/k.
pub fn wavelength(omega: f64, depth: f64, gravity: f64) -> f64 {
    2.0 * std::f64::consts::PI / wave_number(omega, depth, gravity)
}

/// Group velocity c_g = ½ (ω/k) (1 + 2kd / sinh 2kd).
pub fn group_velocity(omega: f64, depth: f64, gravity: f64) -> f64 {
    let k = wave_number(omega, depth, gravity);
    let kd2 = 2.0 * k * depth;
    let factor = if kd2 > 40.0 {
        1.0
    } else {
        1.0 + kd2 / kd2.sinh()
    };
    0.5 * omega / k * factor
}

/// The damping per metre that a 2-D section's radiated waves imply: a section heaving
/// at amplitude η sends waves of amplitude ζ to both sides, each carrying the energy
/// flux ½ ρ g ζ² c_g, which balances the mean power ½ b ω² η² the damping takes, so
/// b = 2 ρ g c_g (ζ/η)² / ω² with the finite-depth group velocity; in deep water
/// (c_g = g/2ω) this is ρ g² (ζ/η)²/ω³.
pub fn section_wave_damping(ratio: f64, omega: f64, depth: f64, gravity: f64, density: f64) -> f64 {
    2.0 * density * gravity * group_velocity(omega, depth, gravity) * ratio * ratio
        / (omega * omega)
}

/// The first evanescent wave number k₁ of finite depth d: the root of
/// ω² = −g k₁ tan(k₁ d) in (π/2d, π/d), by bisection; the local (non-propagating) flow
/// near a body decays as exp(−k₁ x) at best.
pub fn first_evanescent_wave_number(omega: f64, depth: f64, gravity: f64) -> f64 {
    let f = |k: f64| omega * omega + gravity * k * (k * depth).tan();
    let pi = std::f64::consts::PI;
    let (mut a, mut b) = (0.5 * pi / depth * (1.0 + 1e-12), pi / depth * (1.0 - 1e-12));
    // f → −∞ just above π/2d and → ω² > 0 at π/d
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if f(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// How much of the local (non-propagating) flow round a 2-D body is left at `distance`
/// from it, as a fraction of its size at the body: in deep water it falls as 1/(k x)²
/// (the non-wave part of the 2-D source's Green function), in depth d no slower than
/// the first evanescent mode, exp(−k₁ x); the smaller of the two. A wave probe where
/// this is more than a few per cent reads the local flow with the radiated wave.
pub fn near_field_fraction(distance: f64, omega: f64, depth: f64, gravity: f64) -> f64 {
    let kx = wave_number(omega, depth, gravity) * distance;
    let deep = (1.0 / (kx * kx)).min(1.0);
    let evanescent = (-first_evanescent_wave_number(omega, depth, gravity) * distance).exp();
    deep.min(evanescent)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_papers_table_2_lists_deep_water_wavelengths() {
        // Table 2 of the paper (ω, λ, d): its λ is 2πg/ω², the deep-water value, even
        // where the tank is shallow for the wave (ω = 0.2 in 61.64 m: 741 m, not 1541 m).
        for (omega, lambda, d) in [
            (0.2, 1540.9, 61.64),
            (0.6, 171.22, 61.64),
            (1.0, 61.638, 30.69),
            (2.0, 15.410, 30.69),
        ] {
            assert_relative_eq!(wavelength(omega, 1e4, 9.81), lambda, max_relative = 2e-4);
            assert!(wavelength(omega, d, 9.81) <= lambda * (1.0 + 1e-9));
        }
        assert_relative_eq!(wavelength(0.2, 61.64, 9.81), 740.06, max_relative = 1e-4);
        // ω = 2.0 in 30.69 m is deep: the finite-depth value agrees
        assert_relative_eq!(wavelength(2.0, 30.69, 9.81), 15.410, max_relative = 2e-4);
    }

    #[test]
    fn deep_and_shallow_limits() {
        let g = 9.81;
        // deep: c_g = c/2; shallow: c_g = √(g d)
        let omega = 3.0;
        let k = wave_number(omega, 1000.0, g);
        assert_relative_eq!(k, omega * omega / g, max_relative = 1e-12);
        assert_relative_eq!(
            group_velocity(omega, 1000.0, g),
            0.5 * omega / k,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            group_velocity(0.01, 1.0, g),
            (g * 1.0f64).sqrt(),
            max_relative = 1e-4
        );
    }

    /// The wave damping is the deep-water formula in deep water and grows where the
    /// group velocity does, towards shallow water (c_g → √(g d) against g/2ω).
    #[test]
    fn the_wave_damping_uses_the_group_velocity_of_the_depth() {
        let (g, rho, omega) = (9.81, 1000.0, 2.5);
        let deep = section_wave_damping(0.4, omega, 100.0, g, rho);
        assert_relative_eq!(
            deep,
            rho * g * g * 0.16 / omega.powi(3),
            max_relative = 1e-9
        );
        let d = 1.0;
        let shallow = section_wave_damping(0.4, omega, d, g, rho);
        let want = 2.0 * rho * g * group_velocity(omega, d, g) * 0.16 / (omega * omega);
        assert_relative_eq!(shallow, want, max_relative = 1e-12);
        assert!(shallow > 1.05 * deep, "{shallow} against {deep}");
    }

    #[test]
    fn the_near_field_falls_with_distance_and_faster_in_shallow_water() {
        let (g, omega) = (9.81, 2.5);
        let k1 = first_evanescent_wave_number(omega, 2.0, g);
        assert!(k1 > 0.5 * std::f64::consts::PI / 2.0 && k1 < std::f64::consts::PI / 2.0);
        assert_relative_eq!(
            omega * omega,
            -g * k1 * (k1 * 2.0).tan(),
            max_relative = 1e-9
        );
        let lambda = wavelength(omega, 100.0, g);
        let half = near_field_fraction(0.5 * lambda, omega, 100.0, g);
        let one = near_field_fraction(lambda, omega, 100.0, g);
        assert_relative_eq!(
            half,
            1.0 / std::f64::consts::PI.powi(2),
            max_relative = 1e-9
        );
        assert!(one < half);
        assert!(near_field_fraction(0.5 * lambda, omega, 2.0, g) < half);
    }
}
