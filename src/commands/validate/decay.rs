//! Free decays of the coupled solver (the box section's heave, the barge's wet 2VB) against forced runs' coefficients.

use super::*;

/// Applies `--dx` to a built-in case: positive and at most half the draft.
pub(super) fn set_dx(case: &mut crate::case::Case, dx: Option<f64>, draft: f64) -> Result<()> {
    if let Some(dx) = dx {
        if !(dx.is_finite() && dx > 0.0 && dx <= 0.5 * draft) {
            anyhow::bail!(
                "--dx {dx}: must be positive and at most half the draft ({} m)",
                0.5 * draft
            );
        }
        case.fluid
            .as_mut()
            .expect("the built-in case has [fluid]")
            .dx = dx;
    }
    Ok(())
}

/// Applies `--dx` and `--duration` to a built-in coupled case, naming the option when
/// a value is out of range.
pub(super) fn adjust_coupled_case(
    case: &mut crate::case::Case,
    dx: Option<f64>,
    duration: Option<f64>,
) -> Result<()> {
    let draft = case.hull()?.draft;
    set_dx(case, dx, draft)?;
    let spec = case
        .coupled
        .as_mut()
        .expect("the built-in case has [coupled]");
    if let Some(d) = duration {
        if !(d.is_finite() && d > spec.release_time) {
            anyhow::bail!(
                "--duration {d}: must exceed the release time {} s",
                spec.release_time
            );
        }
        spec.duration = d;
    }
    Ok(())
}

/// The free decay of `mode` in the coupled `case` against a forced run of that mode
/// with the radiation settings `forced` (frequency, amplitude, settling and tank are
/// set here) on the same hull, modes, spacing and tank design, at the frequency the
/// decay oscillates at. The forced run settles as long as the body is held before its
/// release and moves with the decay's first excursion. A finished decay is not rerun
/// (its record is analysed again), a finished forced job is not repeated. Errs, after
/// printing, when a criterion is missed.
pub(super) fn decay_against_forced(
    case: &crate::case::Case,
    mode: &str,
    mut forced: coupling::RadiationSpec,
    criteria: &DecayCriteria,
    out: &std::path::Path,
    quiet: bool,
) -> Result<DecayCheck> {
    let spec = case.coupled.clone().expect("a coupled case");
    let dx = case.fluid()?.dx;
    let decay_dir = out.join(format!("decay-dx{dx:.4}-t{:.1}", spec.duration));
    let finished = decay_dir.join("summary.json");
    if crate::runner::finished_record::<crate::commands::coupled::CoupledSummary>(&finished)?
        .is_some()
    {
        println!(
            "(the decay in {} is finished: its record is read back)",
            decay_dir.display()
        );
    } else {
        let resume = decay_dir.join("checkpoint.bin").exists();
        crate::commands::coupled::run(case, &decay_dir, resume, quiet)?;
    }
    let summary: crate::commands::coupled::CoupledSummary =
        serde_json::from_str(&std::fs::read_to_string(&finished)?)
            .with_context(|| format!("reading {}", finished.display()))?;
    let structural = summary
        .modes
        .iter()
        .find(|m| m.name == mode)
        .with_context(|| format!("the coupled run has no mode {mode}"))?;
    let mut record = coupling::numeric_csv::NumericCsv::read(&decay_dir.join("coupled.csv"))?;
    record.drop_before(spec.release_time)?;
    let q = record.column(&format!("q_{mode}"))?;
    let decay = crate::commands::coupled::decay_of_record(record.column("time")?, q, spec.duration)
        .with_context(|| format!(
            "the free decay of {mode} shows fewer than three extremes above 5 % of the first: it is overdamped or the record is too short (see coupled.csv in {})",
            decay_dir.display()
        ))?;
    let omega = 2.0 * std::f64::consts::PI / decay.period;
    let first_excursion = q.iter().fold(0.0f64, |m, q| m.max((q - decay.mean).abs()));

    forced.modes = vec![mode.to_string()];
    forced.frequencies = vec![omega];
    forced.overrides.clear();
    forced.section_layers = spec.section_layers;
    forced.tank = spec.tank.clone();
    forced.settle_periods = (spec.release_time / decay.period).round().max(1.0);
    forced.amplitude = first_excursion.clamp(0.2 * forced.amplitude, forced.amplitude);
    let amplitude = forced.amplitude;
    let mut forced_case = case.clone();
    forced_case.coupled = None;
    forced_case.reference = None;
    forced_case.radiation = Some(forced);
    let rc = coupling::radiation_case::from_case(&forced_case)?;
    let job = coupling::radiation_case::job(&rc, mode, omega)?;
    let run = rc.run_for(&job)?;
    let r = run
        .force_modes
        .iter()
        .position(|m| m == mode)
        .context("the forced mode is projected")?;
    let (_, reports) = crate::commands::radiation::sweep(
        &forced_case,
        None,
        &out.join(format!("forced-dx{dx:.4}")),
        Parallel::SERIAL,
        crate::commands::radiation::SweepOptions::serial(quiet),
    )?;
    let c = reports
        .first()
        .and_then(|rep| {
            rep.result
                .coefficients
                .iter()
                .find(|c| c.mode_r == mode && c.mode_s == mode)
        })
        .with_context(|| format!("the forced run reports the {mode}-{mode} coefficient"))?;
    let check = DecayCheck {
        period: decay.period,
        log_decrement: decay.log_decrement,
        log_decrement_error: decay.log_decrement_error,
        peaks: decay.peaks,
        mass: structural.mass,
        stiffness: structural.stiffness,
        restoring: run.restoring[r],
        omega,
        added_mass: c.added_mass,
        damping: c.damping,
        damping_spread: c.damping_spread,
    };
    let z = check.damping_ratio();
    println!(
        "decay of {mode}: period {:.4} s (ω = {omega:.4} rad/s), log decrement {} from {} extremes, mean {:+.4}",
        check.period,
        crate::commands::coupled::with_error(check.log_decrement, check.log_decrement_error),
        check.peaks,
        decay.mean
    );
    println!(
        "forced {mode} at ω = {omega:.4} rad/s, amplitude {amplitude:.3}: A = {:.4e}, B = {:.4e} (window spread {:.3e}); m = {:.4e}, k = {:.4e}, C = {:.4e}",
        check.added_mass,
        check.damping,
        check.damping_spread,
        check.mass,
        check.stiffness,
        check.restoring
    );
    let without_c = if check.stiffness > 0.0 {
        format!(
            "; √(k/(m + A)) without C: {:.4} rad/s",
            (check.stiffness / (check.mass + check.added_mass)).sqrt()
        )
    } else {
        String::new()
    };
    println!(
        "wet natural period 2π√((m + A)/(k + C)) = {:.4} s (ω = {:.4} rad/s{without_c}), damping ratio ζ = {z:.4}",
        check.natural_period(),
        2.0 * std::f64::consts::PI / check.natural_period(),
    );
    let mut failures = Vec::new();
    match check.predicted() {
        None => failures.push(format!(
            "the forced run's damping gives ζ = {z:.3} ≥ 1: no oscillation is predicted, yet the decay oscillates"
        )),
        Some((tp, dp)) => {
            let (et, ed) = check.errors();
            println!(
                "{:<16} {:>10} {:>10} {:>8}",
                "", "measured", "predicted", "error"
            );
            println!(
                "{:<16} {:>10.4} {:>10.4} {:>+7.1}%",
                "period (s)",
                check.period,
                tp,
                100.0 * et
            );
            println!(
                "{:<16} {:>10.4} {:>10.4} {:>+7.1}%",
                "log decrement",
                check.log_decrement,
                dp,
                100.0 * ed
            );
            let (low, high) = check.predicted_decrement_range();
            println!(
                "decrement: measured ± one standard error {}; predicted {dp:.4}, {low:.4} to {} with B ± its window spread",
                check
                    .log_decrement_error
                    .map_or("not available (three extremes)".into(), |e| format!(
                        "{:.4} to {:.4}",
                        check.log_decrement - e,
                        check.log_decrement + e
                    )),
                high.map_or("no oscillation".into(), |h| format!("{h:.4}"))
            );
            failures.extend(missed("period", et, criteria.period));
            if let Some(tol) = criteria.log_decrement {
                failures.extend(missed("log decrement", ed, tol));
            }
        }
    }
    if !failures.is_empty() {
        anyhow::bail!("{mode} decay validation: {}", failures.join("; "));
    }
    println!("all criteria met");
    Ok(check)
}

/// Free heave decay of the floating box section (`cases/heave-decay.toml`, built in;
/// optionally at another spacing or duration) against a forced heave run at the
/// frequency it oscillates at (issue 6): the period within 5 % of the damped period
/// that m, A₃₃ and C₃₃ give, the logarithmic decrement within 20 % of the one B₃₃
/// gives. The forced run takes the heaving rectangle's radiation settings.
pub fn heave_decay(
    dx: Option<f64>,
    duration: Option<f64>,
    out: &std::path::Path,
    settings: &[crate::case::Setting],
    quiet: bool,
) -> Result<DecayCheck> {
    let mut case = crate::builtin::parse(crate::builtin::HEAVE_DECAY_CASE, "heave-decay.toml")?
        .with_settings(settings)?;
    adjust_coupled_case(&mut case, dx, duration)?;
    let hull = case.hull()?.clone();
    let spec = case
        .coupled
        .as_ref()
        .expect("the built-in case has [coupled]");
    println!(
        "Free heave decay of a box section B/T = {} (B = {} m, T = {} m), dx = {} m, released at {} s, {} s in all; per metre",
        hull.breadth / hull.draft,
        hull.breadth,
        hull.draft,
        case.fluid()?.dx,
        spec.release_time,
        spec.duration
    );
    let forced =
        crate::builtin::parse(crate::builtin::HEAVE_RECTANGLE_CASE, "heave-rectangle.toml")?
            .radiation
            .expect("the built-in case has [radiation]");
    let criteria = DecayCriteria {
        period: 0.05,
        log_decrement: Some(0.20),
    };
    decay_against_forced(&case, "heave", forced, &criteria, out, quiet)
}

/// Radiation settings of the barge's forced 2VB run, as `cases/barge-coarse.toml`'s
/// (frequency, amplitude cap, settling and tank are set from the decay).
pub(super) const BARGE_FORCED: &str = r#"
modes = ["2VB"]
frequencies = [1.0]
amplitude = 0.2
ramp_periods = 1.5
transient_periods = 0.5
periods = 5

[tank]
depth = 15.0
"#;

/// Free decay of the barge's 2VB mode in water (`cases/barge-2vb-decay.toml`, built in,
/// or a variant of it from `case_file`; optionally at another spacing or duration)
/// against a forced 2VB run at the frequency it oscillates at (issue 6): the wet
/// frequency within 5 % of √((k + C)/(m + A_2VB,2VB(ω))) with A at that frequency (the
/// fluid also adds its hydrostatic restoring C to the beam's k); the decrement is
/// printed, not judged.
pub fn wet_2vb(
    case_file: Option<&std::path::Path>,
    dx: Option<f64>,
    duration: Option<f64>,
    out: &std::path::Path,
    settings: &[crate::case::Setting],
    quiet: bool,
) -> Result<DecayCheck> {
    let mut case = match case_file {
        Some(path) => crate::case::Case::load(path)?,
        None => {
            crate::builtin::parse(crate::builtin::BARGE_2VB_DECAY_CASE, "barge-2vb-decay.toml")?
        }
    }
    .with_settings(settings)?;
    if case.coupled.is_none() {
        anyhow::bail!(
            "--case {}: has no [coupled] table (a variant of cases/barge-2vb-decay.toml is expected)",
            case_file
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        );
    }
    adjust_coupled_case(&mut case, dx, duration)?;
    let spec = case.coupled.as_ref().expect("checked above");
    println!(
        "Free 2VB decay of the barge (L 120 m, B 14 m, T 5.575 m), dx = {:.4} m, released at {} s, {} s in all; whole body",
        case.fluid()?.dx,
        spec.release_time,
        spec.duration
    );
    let forced: coupling::RadiationSpec =
        toml::from_str(BARGE_FORCED).context("the built-in forced-run settings")?;
    let criteria = DecayCriteria {
        period: 0.05,
        log_decrement: None,
    };
    decay_against_forced(&case, "2VB", forced, &criteria, out, quiet)
}
