//! The heaving rectangle against potential flow, native 2-D or as the slab.

use super::*;

/// What the heaving-rectangle validation measured at one frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct HeaveCheck {
    /// ω' = ω √(B/2g).
    pub omega_prime: f64,
    /// a' from the force.
    pub added_mass: f64,
    /// b' from the force.
    pub damping: f64,
    /// ζ/η at the probe nearest one wavelength from the hull.
    pub wave_ratio: f64,
    /// b' from the radiated wave at that probe.
    pub damping_from_waves: f64,
    /// The potential-flow values.
    pub reference: coupling::reference::SectionHeave,
}

impl HeaveCheck {
    /// Relative errors (a', b', b'_waves against b'_force).
    pub fn errors(&self) -> (f64, f64, f64) {
        let r = &self.reference;
        (
            self.added_mass / r.added_mass - 1.0,
            self.damping / r.damping - 1.0,
            self.damping_from_waves / self.damping - 1.0,
        )
    }
}

/// The quasi-2-D heaving rectangle B/T = 2 (`cases/heave-rectangle.toml`, or the
/// built-in copy) at the given ω', optionally at another spacing, against potential
/// flow: a' and b' within `tolerance` (the issue: 10 %), and the damping implied by
/// the radiated wave within `wave_tolerance` (15 %) of the force's. Errs, after
/// printing the table, when a criterion is missed.
pub fn heave_rectangle(
    dx: Option<f64>,
    slab: bool,
    omega_primes: &[f64],
    out: &std::path::Path,
    settings: &[crate::case::Setting],
    quiet: bool,
) -> Result<Vec<HeaveCheck>> {
    use coupling::reference::{heave_rectangle_at, section_scales};
    let mut case =
        crate::builtin::parse(crate::builtin::HEAVE_RECTANGLE_CASE, "heave-rectangle.toml")?
            .with_settings(settings)?;
    let hull = case.hull()?.clone();
    let water = case.water()?.clone();
    let (sw, sa, sb) = section_scales(hull.breadth, hull.draft, water.density, water.gravity);
    for &w in omega_primes {
        if heave_rectangle_at(w).is_none() {
            anyhow::bail!("--omega {w}: the reference table covers ω' = 0.3 … 1.2");
        }
    }
    set_dx(&mut case, dx, hull.draft)?;
    if slab {
        case.fluid
            .as_mut()
            .expect("the built-in case has [fluid]")
            .dimensions = Some(fluid_sph::Dimensions::Three);
    }
    let rad = case
        .radiation
        .as_mut()
        .expect("the built-in case has [radiation]");
    rad.frequencies = omega_primes.iter().map(|w| w / sw).collect();
    crate::builtin::attach_reference(&mut case, out)?;
    let dx = case.fluid()?.dx;
    println!(
        "Heaving rectangle B/T = 2 (B = {} m, T = {} m), dx = {dx} m, {}; potential flow: shared/reference/README.md §4",
        hull.breadth,
        hull.draft,
        if slab {
            "quasi-2-D periodic slab"
        } else {
            "native 2-D"
        }
    );
    let (_, reports) = crate::commands::radiation::sweep(
        &case,
        None,
        out,
        Parallel::SERIAL,
        crate::commands::radiation::SweepOptions::serial(quiet),
    )?;
    let mut checks = Vec::new();
    // one heave job per frequency, in the order of `omega_primes`
    for (report, &wp) in reports.iter().zip(omega_primes) {
        let c = report.heave()?;
        // the probe nearest one wavelength out (SPH waves lose amplitude with distance,
        // and nearer the hull the local field adds to them)
        let wave = report.waves.iter().min_by(|a, b| {
            (a.wavelengths - 1.0)
                .abs()
                .total_cmp(&(b.wavelengths - 1.0).abs())
        });
        checks.push(HeaveCheck {
            omega_prime: wp,
            added_mass: c.added_mass * sa,
            damping: c.damping * sb,
            wave_ratio: wave.and_then(|w| w.amplitude_ratio).unwrap_or(f64::NAN),
            damping_from_waves: wave
                .and_then(|w| w.damping_from_waves)
                .map_or(f64::NAN, |b| b * sb),
            reference: heave_rectangle_at(wp).expect("checked above"),
        });
    }
    println!(
        "{:>5} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>9} {:>7}",
        "ω'", "a'", "ref", "err", "b'", "ref", "err", "ζ/η", "ref", "b'_waves", "vs b'"
    );
    let mut failures = Vec::new();
    for h in &checks {
        let (ea, eb, ew) = h.errors();
        println!(
            "{:>5.2} {:>7.3} {:>7.3} {:>+6.1}% {:>7.3} {:>7.3} {:>+6.1}% {:>7.3} {:>7.3} {:>9.3} {:>+6.1}%",
            h.omega_prime,
            h.added_mass,
            h.reference.added_mass,
            100.0 * ea,
            h.damping,
            h.reference.damping,
            100.0 * eb,
            h.wave_ratio,
            h.reference.wave_ratio,
            h.damping_from_waves,
            100.0 * ew
        );
        for (what, e, tol) in [
            ("a'", ea, 0.10),
            ("b'", eb, 0.10),
            ("b'_waves/b'", ew, 0.15),
        ] {
            failures.extend(missed(&format!("{what} at ω' = {}", h.omega_prime), e, tol));
        }
    }
    if !failures.is_empty() {
        anyhow::bail!("heave-rectangle validation: {}", failures.join("; "));
    }
    println!("all criteria met (a', b' within 10 %, wave damping within 15 % of the force's)");
    Ok(checks)
}
