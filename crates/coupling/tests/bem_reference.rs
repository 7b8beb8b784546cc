//! The committed potential-flow references of the barge (`cases/reference/barge-15m-bem.csv`
//! and `barge-paper-bem.csv`, written by `scripts/bem_reference.py` with Capytaine) have the properties potential flow
//! must have for a box barge, so a regenerated or hand-edited file that lost them fails:
//! every mode pair at every frequency, no coupling between symmetric and antisymmetric
//! modes (heave/2VB against pitch/3VB), reciprocity A_rs = A_sr and B_rs = B_sr, positive
//! diagonal added mass and damping, and a heave added mass of the size of the displaced
//! mass.

use std::path::PathBuf;

use coupling::table::{Coefficient, read_csv};

fn table(name: &str) -> Vec<Coefficient> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases/reference")
        .join(name);
    read_csv(&p).unwrap()
}

fn at<'a>(t: &'a [Coefficient], r: &str, s: &str, omega: f64) -> &'a Coefficient {
    t.iter()
        .find(|c| c.mode_r == r && c.mode_s == s && (c.omega - omega).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no row {r},{s} at {omega}"))
}

/// Checks every frequency of `omegas` in `t`.
fn check_symmetric_reciprocal_and_complete(t: &[Coefficient], omegas: &[f64]) {
    let modes = ["heave", "pitch", "2VB", "3VB"];
    let even = |m: &str| m == "heave" || m == "2VB";
    let displaced = 1025.0 * 120.0 * 14.0 * 5.575;
    for &omega in omegas {
        for r in modes {
            let rr = at(t, r, r, omega);
            assert!(rr.added_mass > 0.0 && rr.damping > 0.0, "{rr:?}");
            for s in modes {
                let (rs, sr, ss) = (at(t, r, s, omega), at(t, s, r, omega), at(t, s, s, omega));
                let scale_a = (rr.added_mass * ss.added_mass).sqrt();
                let scale_b = (rr.damping * ss.damping).sqrt();
                if even(r) != even(s) {
                    // rounding of the solver: at 2.0 rad/s, where the dampings are
                    // small, B_heave,pitch is 2.5e-6 of its scale
                    assert!(rs.added_mass.abs() < 1e-5 * scale_a, "{rs:?}");
                    assert!(rs.damping.abs() < 1e-5 * scale_b, "{rs:?}");
                } else {
                    assert!(
                        (rs.added_mass - sr.added_mass).abs() < 0.01 * scale_a,
                        "{rs:?} vs {sr:?}"
                    );
                    assert!(
                        (rs.damping - sr.damping).abs() < 0.03 * scale_b,
                        "{rs:?} vs {sr:?}"
                    );
                }
            }
        }
        let a33 = at(t, "heave", "heave", omega).added_mass;
        assert!(
            a33 > 0.5 * displaced && a33 < 2.0 * displaced,
            "A33 {a33} at {omega}"
        );
    }
}

#[test]
fn the_15_m_reference_is_symmetric_reciprocal_and_complete() {
    // the bottom as a seabed plate in deep water (scripts/bem_reference.py
    // --seabed-plate): Capytaine 3.0's finite-depth Green functions break reciprocity
    // at 1.8 and 2.0 rad/s in 15 m of water, and miss a sixth of the heave damping at 1.6
    let t = table("barge-15m-bem.csv");
    check_symmetric_reciprocal_and_complete(&t, &[1.2, 1.6, 1.8, 2.0]);
    // in short waves the heave damping falls with the frequency
    let b = |w: f64| at(&t, "heave", "heave", w).damping;
    assert!(b(1.2) > b(1.6) && b(1.6) > b(1.8) && b(1.8) > b(2.0));
    // the margin spread (the plate sizes) is a small part of every diagonal term
    for w in [1.2, 1.6, 1.8, 2.0] {
        for m in ["heave", "pitch", "2VB", "3VB"] {
            let c = at(&t, m, m, w);
            assert!(
                c.added_mass_spread < 0.02 * c.added_mass && c.damping_spread < 0.05 * c.damping,
                "{c:?}"
            );
        }
    }
}

#[test]
fn the_paper_depth_reference_is_symmetric_reciprocal_and_complete() {
    // the paper's depths (61.64 m at 0.6, 30.69 m above; 1.2-1.8 rad/s with the seabed
    // plate); 0.2 and 0.4 rad/s fail the script's checks, 2.0 is not computed
    let t = table("barge-paper-bem.csv");
    check_symmetric_reciprocal_and_complete(&t, &[0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8]);
    // heave damping peaks in the paper's range and falls towards short waves
    let b = |w: f64| at(&t, "heave", "heave", w).damping;
    assert!(
        b(0.6) > b(1.0) && b(1.0) > b(1.6),
        "{} {} {}",
        b(0.6),
        b(1.0),
        b(1.6)
    );
}
