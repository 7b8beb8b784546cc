//! A measured coefficient table set beside a reference one (potential flow from a BEM
//! code, or any table of the same columns): each measured A_rs and B_rs with the
//! reference's value at its frequency, their ratio, and the difference on the scale of
//! the reference's diagonal terms, √(|X_rr X_ss|). The ratio reads well for the
//! diagonal terms and the large couplings; the scaled difference is the one that means
//! something for a coupling whose reference is near zero (heave–pitch on a hull
//! symmetric fore and aft), where any ratio is noise over noise.

use std::path::Path;

use serde::Serialize;

use crate::CouplingError;
use crate::table::{Coefficient, diagonal_scale};

/// A reference row is taken to be at a measured row's frequency when the two differ by
/// less than this fraction: reference tables print ω rounded (the heaving rectangle's
/// ω' = 0.8 is 2.505674 rad/s there and 2.5057 in its case). No value is interpolated
/// between frequencies, since a reference may change the water depth with frequency.
pub const FREQUENCY_TOLERANCE: f64 = 1e-4;

/// A coupling whose reference is at least this fraction of √(|X_rr X_ss|) is one that
/// does not vanish, worth a line in the sweep's summary (the symmetry criterion's 2 %).
pub const SIGNIFICANT_COUPLING: f64 = 0.02;

/// One measured coefficient against the reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Frequency of the measurement (rad/s).
    pub omega: f64,
    /// Forced (motion) mode r.
    pub mode_r: String,
    /// Force (projection) mode s.
    pub mode_s: String,
    /// Measured A_rs.
    pub added_mass: f64,
    /// The reference's A_rs.
    pub reference_added_mass: f64,
    /// Measured over reference A_rs.
    pub added_mass_ratio: f64,
    /// (A_rs − reference) / √(|A_rr A_ss|) of the reference; empty where the reference
    /// lacks a diagonal term.
    pub added_mass_error: Option<f64>,
    /// Measured B_rs.
    pub damping: f64,
    /// The reference's B_rs.
    pub reference_damping: f64,
    /// Measured over reference B_rs.
    pub damping_ratio: f64,
    /// (B_rs − reference) / √(|B_rr B_ss|) of the reference; empty where the reference
    /// lacks a diagonal term.
    pub damping_error: Option<f64>,
    /// A diagonal term, or a coupling whose reference added mass or damping is at least
    /// [`SIGNIFICANT_COUPLING`] of √(|X_rr X_ss|): worth a line of the summary. The
    /// others vanish in the reference and are judged by `pair_checks` instead.
    #[serde(skip)]
    pub significant: bool,
}

impl Comparison {
    /// Whether this is a diagonal term (r = s).
    pub fn is_diagonal(&self) -> bool {
        self.mode_r == self.mode_s
    }
}

/// Compares every measured row with the reference's row of the same modes at its
/// frequency (to [`FREQUENCY_TOLERANCE`]); a measured row the reference has no row for
/// is left out. Returns the comparisons in the measured table's order.
pub fn compare(measured: &[Coefficient], reference: &[Coefficient]) -> Vec<Comparison> {
    let find = |omega: f64, r: &str, s: &str| {
        reference.iter().find(|c| {
            c.mode_r == r
                && c.mode_s == s
                && (c.omega - omega).abs() <= FREQUENCY_TOLERANCE * omega.abs()
        })
    };
    measured
        .iter()
        .filter_map(|m| {
            let r = find(m.omega, &m.mode_r, &m.mode_s)?;
            let rr = find(m.omega, &m.mode_r, &m.mode_r);
            let ss = find(m.omega, &m.mode_s, &m.mode_s);
            // the reference's √(|X_rr X_ss|) of one coefficient (added mass or damping)
            let scale = |x: fn(&Coefficient) -> f64| {
                Some(diagonal_scale(rr?, ss?, x)).filter(|&scale| scale > 0.0)
            };
            let error = |x: fn(&Coefficient) -> f64| scale(x).map(|s| (x(m) - x(r)) / s);
            let large = |x: fn(&Coefficient) -> f64| {
                scale(x).is_some_and(|s| x(r).abs() >= SIGNIFICANT_COUPLING * s)
            };
            let significant =
                m.mode_r == m.mode_s || large(|c| c.added_mass) || large(|c| c.damping);
            Some(Comparison {
                omega: m.omega,
                mode_r: m.mode_r.clone(),
                mode_s: m.mode_s.clone(),
                added_mass: m.added_mass,
                reference_added_mass: r.added_mass,
                added_mass_ratio: m.added_mass / r.added_mass,
                added_mass_error: error(|c| c.added_mass),
                damping: m.damping,
                reference_damping: r.damping,
                damping_ratio: m.damping / r.damping,
                damping_error: error(|c| c.damping),
                significant,
            })
        })
        .collect()
}

/// The columns of [`write_csv`], in [`Comparison`]'s order.
pub const CSV_HEADER: [&str; 11] = [
    "omega",
    "mode_r",
    "mode_s",
    "added_mass",
    "reference_added_mass",
    "added_mass_ratio",
    "added_mass_error",
    "damping",
    "reference_damping",
    "damping_ratio",
    "damping_error",
];

/// Writes the comparisons as CSV under [`CSV_HEADER`] (the header alone where nothing
/// could be compared); a missing scaled error is an empty field.
pub fn write_csv(path: &Path, rows: &[Comparison]) -> Result<(), CouplingError> {
    crate::table::write_rows(path, Some(&CSV_HEADER), rows)
}

/// A line of text for a comparison: "ω = 1.2: A_heave,heave = 9.19e6 against the
/// reference's 1.060e7 (0.87 ×); B_heave,heave = 1.23e7 against 2.700e6 (4.56 ×)", with
/// the scaled errors added for a coupling.
pub fn describe(c: &Comparison) -> String {
    let term = |x: &str| format!("{x}_{},{}", c.mode_r, c.mode_s);
    let error = |e: Option<f64>, x: &str| match (c.is_diagonal(), e) {
        (false, Some(e)) => format!(
            ", off by {:.1} % of √({x}_{r},{r} {x}_{s},{s})",
            100.0 * e,
            r = c.mode_r,
            s = c.mode_s
        ),
        _ => String::new(),
    };
    format!(
        "ω = {}: {} = {:.3e} against the reference's {:.3e} ({:.2} ×{}); {} = {:.3e} against {:.3e} ({:.2} ×{})",
        c.omega,
        term("A"),
        c.added_mass,
        c.reference_added_mass,
        c.added_mass_ratio,
        error(c.added_mass_error, "A"),
        term("B"),
        c.damping,
        c.reference_damping,
        c.damping_ratio,
        error(c.damping_error, "B"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(r: &str, s: &str, omega: f64, a: f64, b: f64) -> Coefficient {
        Coefficient {
            mode_r: r.into(),
            mode_s: s.into(),
            omega,
            added_mass: a,
            damping: b,
            added_mass_spread: 0.0,
            damping_spread: 0.0,
            past_reflections: false,
        }
    }

    #[test]
    fn each_measured_term_meets_the_reference_at_its_frequency_with_ratio_and_scaled_error() {
        let measured = vec![
            row("heave", "heave", 1.2, 9.0e6, 1.2e7),
            row("heave", "2VB", 1.2, -5.0e5, -3.0e5),
            row("heave", "pitch", 1.2, 6.0e4, 1.0e4),
            // no reference at this frequency: left out
            row("heave", "heave", 1.6, 8.0e6, 1.0e7),
        ];
        let reference = vec![
            // printed rounded, within the tolerance of 1.2
            row("heave", "heave", 1.200_01, 1.0e7, 3.0e6),
            row("2VB", "2VB", 1.2, 2.5e6, 7.5e5),
            row("heave", "2VB", 1.2, -4.0e5, -1.5e5),
            row("pitch", "pitch", 1.2, 4.0e6, 1.2e6),
            row("heave", "pitch", 1.2, -1.0, 0.5),
            // another frequency, further than the tolerance
            row("heave", "heave", 1.21, 1.1e7, 3.1e6),
        ];
        let c = compare(&measured, &reference);
        assert_eq!(c.len(), 3, "{c:?}");
        let d = &c[0];
        assert!(d.is_diagonal());
        assert_eq!(d.reference_added_mass, 1.0e7);
        assert!((d.added_mass_ratio - 0.9).abs() < 1e-12);
        assert!((d.damping_ratio - 4.0).abs() < 1e-12);
        assert!((d.added_mass_error.unwrap() + 0.1).abs() < 1e-12);
        assert!((d.damping_error.unwrap() - 3.0).abs() < 1e-12);
        // heave-2VB on √(1e7 · 2.5e6) = 5e6 and √(3e6 · 7.5e5) = 1.5e6
        let h2 = &c[1];
        assert!((h2.added_mass_ratio - 1.25).abs() < 1e-12);
        assert!((h2.added_mass_error.unwrap() + 0.02).abs() < 1e-12);
        assert!((h2.damping_error.unwrap() + 0.1).abs() < 1e-12);
        assert!(d.significant && h2.significant);
        // heave-pitch: the reference vanishes, the ratio is noise, the error is 1 %
        let hp = &c[2];
        let scale = (1.0e7f64 * 4.0e6).sqrt();
        assert!((hp.added_mass_error.unwrap() - (6.0e4 + 1.0) / scale).abs() < 1e-12);
        assert!(!hp.significant);
        // a coupling whose reference damping alone is large is still worth its line
        // (B_heave,pitch 1e5 on √(3e6 · 1.2e6) = 1.9e6, 5 %)
        let damped: Vec<Coefficient> = reference
            .iter()
            .map(|c| match (c.mode_r.as_str(), c.mode_s.as_str()) {
                ("heave", "pitch") => row("heave", "pitch", 1.2, -1.0, 1.0e5),
                _ => c.clone(),
            })
            .collect();
        let c = compare(&measured, &damped);
        assert!(c[2].significant, "{:?}", c[2]);
        let line = describe(h2);
        assert!(
            line.starts_with("ω = 1.2: A_heave,2VB = -5.000e5 against the reference's -4.000e5 (1.25 ×, off by -2.0 % of √(A_heave,heave A_2VB,2VB))"),
            "{line}"
        );
        assert!(!describe(d).contains("off by"), "{}", describe(d));
    }

    #[test]
    fn a_coupling_without_reference_diagonals_has_no_scaled_error_and_the_csv_leaves_it_empty() {
        let measured = vec![row("heave", "2VB", 1.2, -5.0e5, -3.0e5)];
        let reference = vec![row("heave", "2VB", 1.2, -4.0e5, -1.5e5)];
        let c = compare(&measured, &reference);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].added_mass_error, None);
        assert!(!c[0].significant);
        let path =
            std::env::temp_dir().join(format!("reference-comparison-{}.csv", std::process::id()));
        write_csv(&path, &c).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], CSV_HEADER.join(","));
        assert_eq!(
            lines[1],
            "1.2,heave,2VB,-500000.0,-400000.0,1.25,,-300000.0,-150000.0,2.0,"
        );
        write_csv(&path, &[]).unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap().trim(),
            CSV_HEADER.join(",")
        );
        std::fs::remove_file(&path).ok();
    }
}
