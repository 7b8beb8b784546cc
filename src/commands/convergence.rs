//! `hydroelastic validate convergence`: the resolution study of a 2-D section's heave
//! coefficients. Each section case runs at dx = T/n for every n asked, at small
//! amplitude and the non-dimensional frequencies asked, each frequency in water at
//! least half its wavelength deep (deep water, as the potential-flow references are);
//! every (case, n) is an ordinary sweep in its own folder, so finished jobs are read
//! back and an interrupted one resumes from its checkpoint. The table gives a', b' and
//! the wave damping b'_w per dx, the observed order of convergence of each and its
//! Richardson limit ([`coupling::convergence`]), and a log-log plot of the error
//! against potential flow.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::case::Case;
use crate::commands::radiation::Parallel;
use crate::plot::{Chart, Series, Style, write_chart};
use coupling::convergence::{Extrapolation, Sample, extrapolate, window_standard_error};
use coupling::radiation::FrequencyOverride;
use coupling::reference::section_scales;

/// A section case of the study: a label for the tables and its case text.
pub struct StudyCase {
    /// Label (the case file's stem).
    pub label: String,
    /// The case.
    pub case: Case,
    /// The potential-flow table its `[reference]` names, embedded, for a built-in case.
    pub embedded_reference: Option<&'static str>,
}

/// The study's settings.
pub struct Study {
    /// Particles across the draft, one run per value (dx = T/n).
    pub resolutions: Vec<usize>,
    /// Non-dimensional frequencies ω' = ω √(B/2g).
    pub omega_primes: Vec<f64>,
    /// Motion amplitude q_a (m).
    pub amplitude: f64,
    /// Output folder.
    pub out: PathBuf,
    /// No progress display.
    pub quiet: bool,
}

/// The built-in cases: the sharp rectangle B/T = 2 and the section with bilges rounded
/// to T/2, both on the scheme of `cases/heave-rectangle-shifting.toml`.
pub fn builtin_cases() -> Result<Vec<StudyCase>> {
    let parse = |text: &'static str, name: &str, reference: &'static str| -> Result<StudyCase> {
        Ok(StudyCase {
            label: name.trim_end_matches(".toml").to_string(),
            case: crate::builtin::parse(text, name)?,
            embedded_reference: Some(reference),
        })
    };
    Ok(vec![
        parse(
            crate::builtin::CONVERGENCE_SHARP_CASE,
            "heave-rectangle-shifting.toml",
            crate::builtin::HEAVE_RECTANGLE_REFERENCE,
        )?,
        parse(
            crate::builtin::CONVERGENCE_ROUNDED_CASE,
            "heave-rectangle-bilge.toml",
            crate::builtin::ROUNDED_SECTION_REFERENCE,
        )?,
    ])
}

/// One job's non-dimensional result.
#[derive(Debug, Clone)]
struct Row {
    label: String,
    omega_prime: f64,
    resolution: usize,
    dx_over_draft: f64,
    a: f64,
    /// Standard error of `a` over the windows a period apart.
    a_error: f64,
    b: f64,
    b_error: f64,
    b_waves: f64,
    a_ref: f64,
    b_ref: f64,
}

/// Linear interpolation of the reference's heave row at `omega`; `None` outside it.
fn reference_at(rows: &[coupling::Coefficient], omega: f64) -> Option<(f64, f64)> {
    let mut heave: Vec<&coupling::Coefficient> = rows
        .iter()
        .filter(|c| c.mode_r == "heave" && c.mode_s == "heave")
        .collect();
    heave.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    let tol = 1e-4 * omega;
    if let Some(c) = heave.iter().find(|c| (c.omega - omega).abs() <= tol) {
        return Some((c.added_mass, c.damping));
    }
    let k = heave.iter().position(|c| c.omega > omega)?;
    let (lo, hi) = (heave.get(k.checked_sub(1)?)?, heave[k]);
    let s = (omega - lo.omega) / (hi.omega - lo.omega);
    Some((
        lo.added_mass + s * (hi.added_mass - lo.added_mass),
        lo.damping + s * (hi.damping - lo.damping),
    ))
}

/// The case at dx = T/`resolution`, forcing `omegas` (rad/s) at `amplitude`, each in
/// water max(λ/2, 4T) deep (λ the deep-water wavelength). A frequency the case already
/// overrides (within 1e-4 of it) keeps its other overrides; its amplitude and depth are
/// the study's.
fn variant(case: &Case, resolution: usize, omegas: &[f64], amplitude: f64) -> Result<Case> {
    let mut c = case.clone();
    let draft = c.hull()?.draft;
    let g = c.water()?.gravity;
    c.fluid.as_mut().context("a section case has [fluid]")?.dx = draft / resolution as f64;
    let rad = c
        .radiation
        .as_mut()
        .context("a section case has [radiation]")?;
    rad.frequencies = omegas.to_vec();
    rad.amplitude = amplitude;
    let old = std::mem::take(&mut rad.overrides);
    rad.overrides = omegas
        .iter()
        .map(|&omega| {
            let half_wavelength = std::f64::consts::PI * g / (omega * omega);
            let kept = old
                .iter()
                .find(|o| (o.omega - omega).abs() <= 1e-4 * omega)
                .cloned();
            FrequencyOverride {
                omega,
                amplitude: None,
                depth: Some(half_wavelength.max(4.0 * draft)),
                ..kept.unwrap_or(FrequencyOverride {
                    omega,
                    amplitude: None,
                    depth: None,
                    wave_zone: None,
                    damping_zone: None,
                    duration: None,
                    ramp_periods: None,
                    accept_short_tank: false,
                })
            }
        })
        .collect();
    Ok(c)
}

/// Runs (or reads back) the study and writes `convergence.csv`,
/// `convergence_summary.csv` and a plot per case into `study.out`; prints the table.
pub fn run(cases: Vec<StudyCase>, study: &Study) -> Result<()> {
    if study.resolutions.iter().any(|&n| n < 3) {
        anyhow::bail!("--resolution: every value needs at least 3 particles across the draft");
    }
    if !(study.amplitude.is_finite() && study.amplitude > 0.0) {
        anyhow::bail!("--amplitude must be positive (got {})", study.amplitude);
    }
    std::fs::create_dir_all(&study.out)
        .with_context(|| format!("cannot create the folder {}", &study.out.display()))?;
    let mut rows = Vec::new();
    for sc in &cases {
        let hull = sc.case.hull()?.clone();
        let water = sc.case.water()?.clone();
        let (sw, sa, sb) = section_scales(hull.breadth, hull.draft, water.density, water.gravity);
        let omegas: Vec<f64> = study.omega_primes.iter().map(|w| w / sw).collect();
        for &n in &study.resolutions {
            let dir = study.out.join(&sc.label).join(format!("T{n}"));
            let mut case = variant(&sc.case, n, &omegas, study.amplitude)?;
            if let Some(table) = sc.embedded_reference {
                crate::builtin::attach_table(&mut case, &dir, table)?;
            }
            let reference = match &case.reference {
                Some(_) => {
                    let rc = coupling::radiation_case::from_case(&case)?;
                    crate::commands::radiation::reference_rows(&case, &rc)?
                }
                None => Vec::new(),
            };
            println!("{} at dx = T/{n}: {}", sc.label, dir.display());
            let (_, reports) = crate::commands::radiation::sweep(
                &case,
                None,
                &dir,
                Parallel::SERIAL,
                crate::commands::radiation::SweepOptions::serial(study.quiet),
            )?;
            for (report, &wp) in reports.iter().zip(&study.omega_primes) {
                let c = report.heave()?;
                // the probe farthest out: nearer the hull the local flow adds to the wave
                let wave = report
                    .waves
                    .iter()
                    .filter(|w| w.damping_from_waves.is_some())
                    .max_by(|a, b| a.wavelengths.total_cmp(&b.wavelengths));
                let (a_ref, b_ref) =
                    reference_at(&reference, c.omega).unwrap_or((f64::NAN, f64::NAN));
                let (a_error, b_error) =
                    window_errors(&dir.join(report.result.job.folder()).join("windows.csv"))?;
                rows.push(Row {
                    label: sc.label.clone(),
                    omega_prime: wp,
                    resolution: n,
                    dx_over_draft: 1.0 / n as f64,
                    a: c.added_mass * sa,
                    a_error: a_error * sa,
                    b: c.damping * sb,
                    b_error: b_error * sb,
                    b_waves: wave
                        .and_then(|w| w.damping_from_waves)
                        .map_or(f64::NAN, |b| b * sb),
                    a_ref: a_ref * sa,
                    b_ref: b_ref * sb,
                });
            }
        }
    }
    write_outputs(&rows, study)
}

/// The standard errors of the heave job's A and B in its `windows.csv`
/// ([`coupling::convergence::window_standard_error`]).
fn window_errors(path: &Path) -> Result<(f64, f64)> {
    let mut reader =
        csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let headers = reader.headers()?.clone();
    let column = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .with_context(|| format!("{}: no column {name}", path.display()))
    };
    let (r, s, a, b) = (
        column("mode_r")?,
        column("mode_s")?,
        column("added_mass")?,
        column("damping")?,
    );
    let (mut added, mut damping) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.with_context(|| format!("reading {}", path.display()))?;
        if record.get(r) == Some("heave") && record.get(s) == Some("heave") {
            let number = |k: usize| -> Result<f64> {
                record
                    .get(k)
                    .and_then(|v| v.parse().ok())
                    .with_context(|| format!("{}: a value is not a number", path.display()))
            };
            added.push(number(a)?);
            damping.push(number(b)?);
        }
    }
    Ok((
        window_standard_error(&added),
        window_standard_error(&damping),
    ))
}

/// The quantities of the study: name, value, scatter, reference of a row.
type Quantity = (&'static str, fn(&Row) -> (f64, f64, f64));

const QUANTITIES: [Quantity; 3] = [
    ("a'", |r| (r.a, r.a_error, r.a_ref)),
    ("b'", |r| (r.b, r.b_error, r.b_ref)),
    // the wave's damping has no window error of its own: the force's stands for it
    ("b'_w", |r| (r.b_waves, r.b_error, r.b_ref)),
];

fn write_outputs(rows: &[Row], study: &Study) -> Result<()> {
    let mut table = String::from(
        "case,omega_prime,resolution,dx_over_draft,added_mass,added_mass_error,damping,damping_error,damping_from_waves,reference_added_mass,reference_damping\n",
    );
    for r in rows {
        writeln!(
            table,
            "{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            r.label,
            r.omega_prime,
            r.resolution,
            r.dx_over_draft,
            r.a,
            r.a_error,
            r.b,
            r.b_error,
            r.b_waves,
            r.a_ref,
            r.b_ref
        )?;
    }
    write(&study.out.join("convergence.csv"), &table)?;
    let mut summary = String::from(
        "case,omega_prime,quantity,finest_resolution,finest_value,order,order_at_bound,limit,limit_error,gci,reference,limit_error_of_reference\n",
    );
    println!(
        "{:<28} {:>5} {:>5} {:>8} {:>8} {:>7} {:>16} {:>7} {:>8}",
        "case", "ω'", "", "finest", "ref", "order", "limit", "GCI", "vs ref"
    );
    let mut labels: Vec<&str> = rows.iter().map(|r| r.label.as_str()).collect();
    labels.dedup();
    for label in labels {
        let mut chart = Chart {
            title: format!("{label}: error against potential flow"),
            x_label: "log10(dx/T)".into(),
            y_label: "log10 |value/potential flow − 1|".into(),
            note: String::new(),
            series: Vec::new(),
        };
        for &wp in &study.omega_primes {
            let of: Vec<&Row> = rows
                .iter()
                .filter(|r| r.label == label && r.omega_prime == wp)
                .collect();
            let Some(finest) = of.iter().max_by_key(|r| r.resolution) else {
                continue;
            };
            for (name, get) in QUANTITIES {
                let samples: Vec<Sample> = of
                    .iter()
                    .map(|r| {
                        let (value, sigma, _) = get(r);
                        Sample {
                            dx: r.dx_over_draft,
                            value,
                            sigma,
                        }
                    })
                    .collect();
                let (fine, _, reference) = get(finest);
                let e = extrapolate(&samples);
                summary_line(
                    &mut summary,
                    label,
                    wp,
                    name,
                    finest.resolution,
                    fine,
                    reference,
                    e,
                )?;
                chart.series.push(Series {
                    name: format!("{name} at ω' = {wp}"),
                    points: of
                        .iter()
                        .map(|r| {
                            let (v, _, re) = get(r);
                            (r.dx_over_draft.log10(), (v / re - 1.0).abs().log10())
                        })
                        .collect(),
                    style: Style::Line,
                    errors: Vec::new(),
                });
            }
        }
        let plots = study.out.join("plots");
        std::fs::create_dir_all(&plots)
            .with_context(|| format!("cannot create the folder {}", &plots.display()))?;
        for ext in ["png", "svg"] {
            write_chart(&plots.join(format!("{label}-convergence.{ext}")), &chart)?;
        }
    }
    write(&study.out.join("convergence_summary.csv"), &summary)?;
    Ok(())
}

/// Prints and appends one summary line: the finest value, the observed order and the
/// limit with its uncertainties, against the reference.
#[allow(clippy::too_many_arguments)]
fn summary_line(
    summary: &mut String,
    label: &str,
    wp: f64,
    name: &str,
    finest_resolution: usize,
    fine: f64,
    reference: f64,
    e: Option<Extrapolation>,
) -> Result<()> {
    match e {
        Some(e) => {
            let bound = if e.order_at_bound { " (at bound)" } else { "" };
            println!(
                "{label:<28} {wp:>5} {name:>5} {fine:>8.4} {reference:>8.4} {:>7.2} {:>8.4} ± {:<6.4} {:>7.4} {:>+7.1}%{bound}",
                e.order,
                e.limit,
                e.limit_error,
                e.gci,
                100.0 * (e.limit / reference - 1.0)
            );
            writeln!(
                summary,
                "{label},{wp},{name},{finest_resolution},{fine:.6},{:.4},{},{:.6},{:.6},{:.6},{reference:.6},{:.6}",
                e.order,
                e.order_at_bound,
                e.limit,
                e.limit_error,
                e.gci,
                e.limit / reference - 1.0
            )?;
        }
        None => {
            println!(
                "{label:<28} {wp:>5} {name:>5} {fine:>8.4} {reference:>8.4}   (fewer than three resolutions: no order)"
            );
            writeln!(
                summary,
                "{label},{wp},{name},{finest_resolution},{fine:.6},,,,,,{reference:.6},"
            )?;
        }
    }
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}
