//! Potential-flow reference values the radiation runs are validated against.
//!
//! The two-dimensional heaving rectangle of breadth-to-draft ratio B/T = 2 in deep
//! water, in the normalisation of Vugts (1968): ω' = ω √(B/2g), a' = a₃₃/(ρBT),
//! b' = b₃₃/(ρBT) · √(B/2g), per unit length, and the radiated wave amplitude ratio ζ/η.
//! Values of a 2-D close-fit (Frank) potential-flow calculation, as tabulated in
//! `shared/reference/README.md` §4 (which also reports a 3-D Capytaine check within
//! 3 % and 5 %).

/// One row of the heaving-rectangle table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionHeave {
    /// ω' = ω √(B/2g).
    pub omega: f64,
    /// a' = a₃₃/(ρBT).
    pub added_mass: f64,
    /// b' = b₃₃/(ρBT) √(B/2g).
    pub damping: f64,
    /// ζ/η, radiated wave over heave amplitude.
    pub wave_ratio: f64,
}

/// The table for B/T = 2 at ω' = 0.3 … 1.2.
pub const HEAVE_RECTANGLE_BT2: [SectionHeave; 10] = [
    row(0.3, 1.317, 0.392, 0.145),
    row(0.4, 1.040, 0.414, 0.230),
    row(0.5, 0.886, 0.396, 0.315),
    row(0.6, 0.815, 0.348, 0.387),
    row(0.7, 0.802, 0.283, 0.440),
    row(0.8, 0.825, 0.213, 0.467),
    row(0.9, 0.867, 0.151, 0.468),
    row(1.0, 0.916, 0.100, 0.447),
    row(1.1, 0.963, 0.063, 0.408),
    row(1.2, 1.003, 0.037, 0.359),
];

const fn row(omega: f64, added_mass: f64, damping: f64, wave_ratio: f64) -> SectionHeave {
    SectionHeave {
        omega,
        added_mass,
        damping,
        wave_ratio,
    }
}

/// The reference at ω' by linear interpolation; `None` outside the table.
pub fn heave_rectangle_at(omega_prime: f64) -> Option<SectionHeave> {
    let t = &HEAVE_RECTANGLE_BT2;
    if !(t[0].omega - 1e-9..=t[t.len() - 1].omega + 1e-9).contains(&omega_prime) {
        return None;
    }
    let i = t
        .iter()
        .position(|r| r.omega >= omega_prime - 1e-9)
        .unwrap_or(t.len() - 1)
        .max(1);
    let (a, b) = (t[i - 1], t[i]);
    let w = ((omega_prime - a.omega) / (b.omega - a.omega)).clamp(0.0, 1.0);
    let lerp = |x: f64, y: f64| x + (y - x) * w;
    Some(SectionHeave {
        omega: omega_prime,
        added_mass: lerp(a.added_mass, b.added_mass),
        damping: lerp(a.damping, b.damping),
        wave_ratio: lerp(a.wave_ratio, b.wave_ratio),
    })
}

/// The normalisations of a section of breadth B and draft T in water of density ρ:
/// (ω' per ω, a' per a, b' per b).
pub fn section_scales(breadth: f64, draft: f64, density: f64, gravity: f64) -> (f64, f64, f64) {
    let s = (breadth / (2.0 * gravity)).sqrt();
    let m = density * breadth * draft;
    (s, 1.0 / m, s / m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rows_are_returned_exactly_and_midpoints_interpolated() {
        let r = heave_rectangle_at(0.8).unwrap();
        assert_eq!(
            (r.added_mass, r.damping, r.wave_ratio),
            (0.825, 0.213, 0.467)
        );
        let m = heave_rectangle_at(0.65).unwrap();
        assert!((m.added_mass - 0.5 * (0.815 + 0.802)).abs() < 1e-12);
        assert!(heave_rectangle_at(0.2).is_none() && heave_rectangle_at(1.3).is_none());
    }

    #[test]
    fn the_table_balances_radiated_energy() {
        // b = ρ g² (ζ/η)² / ω³ per metre (waves to both sides), for B = 2, T = 1
        let (b, t, rho, g) = (2.0, 1.0, 1000.0, 9.81);
        let (sw, _, sb) = section_scales(b, t, rho, g);
        for r in HEAVE_RECTANGLE_BT2 {
            let omega = r.omega / sw;
            let b_waves = rho * g * g * r.wave_ratio.powi(2) / omega.powi(3);
            let rel = (b_waves * sb - r.damping).abs() / r.damping;
            assert!(rel < 0.02, "ω' = {}: {rel}", r.omega);
        }
    }
}
