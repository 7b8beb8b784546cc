//! `run` of one job and `sweep` of every job: the tables, the WAMIT file, the NetCDF dataset, the plots and the checks of the table.

use super::*;

/// `hydroelastic run <case> --mode M --omega W --rest`: only the frequency's rest run
/// (a parallel sweep runs these first).
pub fn run_rest(case: &Case, mode: &str, omega: f64, out: &Path, quiet: bool) -> Result<()> {
    let rc = coupling::radiation_case::from_case(case)?;
    if !rc.spec.rest_run {
        bail!("--rest: the case does not ask for rest runs (radiation.rest_run = true)");
    }
    let job = coupling::radiation_case::job(&rc, mode, omega)?;
    ensure_rest_run(&rc, &job, out, quiet)?;
    if !quiet {
        println!("{}: done", job.rest_folder());
    }
    Ok(())
}

/// `hydroelastic run <case> --mode M --omega W`: runs (or resumes) the job; a job that
/// has finished is read back from its `result.json` as a sweep does, unless `rerun`
/// asks for it to be simulated again from the start, and refused where the case no
/// longer lays it out as it ran ([`changed_since_run`]).
pub fn run_one(
    case: &Case,
    mode: &str,
    omega: f64,
    out: &Path,
    resume: bool,
    rerun: bool,
    quiet: bool,
) -> Result<JobReport> {
    let rc = coupling::radiation_case::from_case(case)?;
    let job = coupling::radiation_case::job(&rc, mode, omega)?;
    // read (and check against the hull) before the job runs, not after it
    let (reference, _) = load_reference(case, &rc, &wamit_modes_of(&rc))?;
    let finished =
        || crate::runner::finished_record::<JobReport>(&job_dir(out, &job).join("result.json"));
    let report = if rerun || finished()?.is_none() {
        run_job(&rc, &job, out, resume && !rerun, quiet)?
    } else {
        let report = finished_report(&rc, &job, out)?;
        if !quiet {
            println!(
                "{}: finished before, read back from its result.json (--rerun simulates it again)",
                job.folder()
            );
            print_report(&report);
        }
        report
    };
    if !quiet {
        print_comparisons(&coupling::reference_comparison::compare(
            &report.result.coefficients,
            &reference,
        ));
    }
    Ok(report)
}

/// Prints a line for each diagonal term and each coupling that does not vanish in the
/// reference (the others are judged by the pair checks).
pub(super) fn print_comparisons(comparisons: &[coupling::reference_comparison::Comparison]) {
    for c in comparisons.iter().filter(|c| c.significant) {
        println!("{}", coupling::reference_comparison::describe(c));
    }
}

/// `hydroelastic sweep`: every job (finished ones are read back), then the tables and
/// plots; with `reanalyse`, only the finished jobs, analysed again from their force
/// histories, and nothing simulated. With
/// `parallel.jobs > 1` the pending jobs run as that many parallel child processes
/// (`hydroelastic run`), each with its share of the threads. Returns the coefficient
/// rows and each job's report, in the case's job order.
/// How a sweep analyses and plots.
#[derive(Debug, Clone, Copy, Default)]
pub struct SweepOptions {
    /// Analyse the finished jobs again from their forces instead of reading their
    /// results; run nothing.
    pub reanalyse: bool,
    /// Plot on non-dimensional axes.
    pub nondimensional: bool,
    /// No progress display.
    pub quiet: bool,
}

impl SweepOptions {
    /// Run what is unfinished, plot in SI units.
    pub fn serial(quiet: bool) -> Self {
        Self {
            quiet,
            ..Self::default()
        }
    }
}

pub fn sweep(
    case: &Case,
    case_path: Option<&Path>,
    out: &Path,
    parallel: Parallel,
    options: SweepOptions,
) -> Result<(Vec<Coefficient>, Vec<JobReport>)> {
    let SweepOptions {
        reanalyse,
        nondimensional,
        quiet,
    } = options;
    let jobs = parallel.jobs;
    let rc = coupling::radiation_case::from_case(case)?;
    let wm = wamit_modes_of(&rc);
    // read (and check against the hull) before any job runs, not after the last one
    let (reference, reference_label) = load_reference(case, &rc, &wm)?;
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the folder {}", out.display()))?;
    let all = rc.jobs();
    let (mut finished, mut pending): (Vec<&Job>, Vec<&Job>) = (Vec::new(), Vec::new());
    for j in &all {
        let record = job_dir(out, j).join("result.json");
        if crate::runner::finished_record::<JobReport>(&record)?.is_some() {
            finished.push(j);
        } else {
            pending.push(j);
        }
    }
    if !quiet {
        println!(
            "{}: {} jobs, {} to run, output in {}",
            rc.name,
            all.len(),
            if reanalyse { 0 } else { pending.len() },
            out.display()
        );
    }
    // a finished job of another case (another scheme, tank or motion) is not collected
    // into this case's tables; --reanalyse checks it in reanalyse_job
    if !reanalyse {
        for j in &finished {
            finished_report(&rc, j, out)?;
        }
    }
    // with --reanalyse nothing is simulated: the unfinished jobs are left out
    let pending: Vec<&Job> = if reanalyse {
        if finished.is_empty() {
            bail!("--reanalyse: no finished job in {}", out.display());
        }
        for j in &finished {
            reanalyse_job(&rc, j, out)?;
            if !quiet {
                println!("{}: analysed again from its forces.csv", j.folder());
            }
        }
        if !pending.is_empty() {
            eprintln!(
                "--reanalyse: {} jobs have not finished and are left out of the tables (a \
                 sweep without --reanalyse runs them): {}",
                pending.len(),
                pending
                    .iter()
                    .map(|j| j.folder())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        Vec::new()
    } else {
        pending
    };
    let collected = if reanalyse {
        finished
    } else {
        all.iter().collect()
    };
    if rc.spec.rest_run {
        // one rest run per frequency, before the forced runs that subtract it
        let mut rests: Vec<&Job> = Vec::new();
        for j in &pending {
            if !rests.iter().any(|r| r.rest_folder() == j.rest_folder())
                && crate::runner::finished_record::<RestDone>(
                    &out.join(j.rest_folder()).join(REST_DONE),
                )?
                .is_none()
            {
                rests.push(j);
            }
        }
        if jobs > 1 && rests.len() > 1 {
            let path = case_path
                .context("--jobs needs a case file (the built-in default runs in one process)")?;
            run_parallel(path, out, &rests, parallel, &rc, quiet, true)?;
        } else {
            for j in &rests {
                ensure_rest_run(&rc, j, out, quiet)?;
            }
        }
    }
    if jobs > 1 && pending.len() > 1 {
        let path = case_path
            .context("--jobs needs a case file (the built-in default runs in one process)")?;
        run_parallel(path, out, &pending, parallel, &rc, quiet, false)?;
    } else {
        for j in &pending {
            let resume = job_dir(out, j).join(crate::runner::CHECKPOINT).exists();
            run_job(&rc, j, out, resume, quiet)?;
        }
    }
    let mut rows = Vec::new();
    let mut reports = Vec::new();
    for j in &collected {
        let r = read_report(out, j)?;
        rows.extend(r.result.coefficients.iter().cloned());
        reports.push(r);
    }
    let stale: Vec<String> = collected
        .iter()
        .zip(&reports)
        .filter(|(_, r)| r.analysis < ANALYSIS_REVISION)
        .map(|(j, _)| j.folder())
        .collect();
    if !stale.is_empty() {
        eprintln!(
            "warning: {} of {} jobs were analysed by an older revision of the analysis \
             than this build's ({}): {}; `sweep --reanalyse` recomputes their coefficients \
             from their forces.csv without simulating",
            stale.len(),
            collected.len(),
            ANALYSIS_REVISION,
            stale.join(", ")
        );
    }
    let past: Vec<String> = reports
        .iter()
        .filter(|r| r.result.past_reflections)
        .map(|r| r.result.job.folder())
        .collect();
    if !past.is_empty() {
        eprintln!(
            "warning: {} of {} jobs were analysed past the return of waves reflected from \
             the tank's far walls (accept_short_tank): {}; their rows of coefficients.csv \
             say past_reflections = true",
            past.len(),
            collected.len(),
            past.join(", ")
        );
    }
    coupling::table::write_csv(&out.join("coefficients.csv"), &rows)
        .map_err(anyhow::Error::from)?;
    coupling::wamit::write(&out.join("coefficients.1"), &rows, &wm, rc.density)
        .map_err(anyhow::Error::from)?;
    coupling::dataset::write_netcdf(&out.join("coefficients.nc"), &rows, &dataset_info(&rc))
        .map_err(anyhow::Error::from)?;
    // the box hull is symmetric fore and aft: the modes' parity says which couplings
    // vanish, to 1 % of a mode's largest deflection (a fitted mode's residual is 1e-3)
    let parity: Vec<(String, Option<modes::Parity>)> = rc
        .modes
        .iter()
        .map(|m| (m.name.clone(), m.parity(0.01)))
        .collect();
    let section = rc.spec.section_layers.is_some();
    crate::coefficient_plots::CoefficientPlots {
        rows: &rows,
        reference: &reference,
        reference_label,
        parity: parity.clone(),
        per_metre: section,
        nondimensional: nondimensional.then(|| {
            coupling::hydrostatics::scales(&rc.hull, section, rc.density, rc.scheme.gravity)
        }),
        length_note: if section {
            format!("L = B/2 = {} m", 0.5 * rc.hull.breadth)
        } else {
            format!("L = {} m", rc.hull.length)
        },
    }
    .write(&out.join("plots"), &rc.name)?;
    let checks = coupling::pair_checks::pair_checks(&rows, |name| {
        parity.iter().find(|p| p.0 == name).and_then(|p| p.1)
    });
    coupling::pair_checks::write_csv(&out.join("pair_checks.csv"), &checks)
        .map_err(anyhow::Error::from)?;
    // the table against the case's [reference], where it has one
    let comparisons = coupling::reference_comparison::compare(&rows, &reference);
    let has_reference = case.reference.is_some();
    if has_reference {
        coupling::reference_comparison::write_csv(
            &out.join("reference_comparison.csv"),
            &comparisons,
        )
        .map_err(anyhow::Error::from)?;
    }
    if !quiet {
        for c in &checks {
            println!("{}", coupling::pair_checks::describe(c));
        }
        print_comparisons(&comparisons);
        if has_reference && comparisons.len() < rows.len() {
            println!(
                "{} of {} coefficients have no reference row at their frequency (to {:e} of ω) \
                 and are not compared",
                rows.len() - comparisons.len(),
                rows.len(),
                coupling::reference_comparison::FREQUENCY_TOLERANCE
            );
        }
        println!(
            "wrote coefficients.csv, coefficients.1, coefficients.nc, pair_checks.csv{} and plots/ to {}",
            if has_reference {
                ", reference_comparison.csv"
            } else {
                ""
            },
            out.display()
        );
    }
    Ok((rows, reports))
}

/// The WAMIT mode numbers and scales of the case's modes (pitch in radians at
/// midships), for the `.1` export and a WAMIT reference.
pub(super) fn wamit_modes_of(rc: &RadiationCase) -> Vec<coupling::wamit::WamitMode> {
    let pitch_slope = rc
        .modes
        .iter()
        .find(|m| m.name == "pitch")
        .map(|m| m.slope(0.5 * m.length))
        .unwrap_or(1.0);
    let names: Vec<String> = rc.modes.iter().map(|m| m.name.clone()).collect();
    coupling::wamit::wamit_modes(&names, pitch_slope)
}

/// What a sweep's NetCDF dataset says besides its coefficients: the modes in the
/// case's order, ρ, g, each frequency's water depth, and whether it is per metre.
pub(super) fn dataset_info(rc: &RadiationCase) -> coupling::dataset::DatasetInfo {
    let mut depths: Vec<(f64, f64)> = Vec::new();
    for j in job_depths(rc) {
        if !depths.iter().any(|d| d.0 == j.omega) {
            depths.push((j.omega, j.depth));
        }
    }
    coupling::dataset::DatasetInfo {
        modes: rc.modes.iter().map(|m| m.name.clone()).collect(),
        density: rc.density,
        gravity: rc.scheme.gravity,
        depths,
        per_metre: rc.spec.section_layers.is_some(),
        source: format!(
            "hydroelastic {} (WCSPH forced radiation), case {}",
            env!("CARGO_PKG_VERSION"),
            rc.name
        ),
    }
}

/// The case's `[reference]` rows (none without one), checked against its hull and its
/// jobs' depths, and the legend entry that names its source.
pub(super) fn load_reference(
    case: &Case,
    rc: &RadiationCase,
    wm: &[coupling::wamit::WamitMode],
) -> Result<(Vec<Coefficient>, String)> {
    match &case.reference {
        Some(r) => {
            let loaded = r.load(case, wm, rc.density, &job_depths(rc))?;
            Ok((loaded.rows, r.label(&loaded.path)))
        }
        None => Ok((Vec::new(), String::new())),
    }
}

/// The rows of the case's `[reference]` table, read and checked against the case as a
/// sweep reads them (empty without one).
pub(crate) fn reference_rows(case: &Case, rc: &RadiationCase) -> Result<Vec<Coefficient>> {
    load_reference(case, rc, &wamit_modes_of(rc)).map(|r| r.0)
}

/// Every job's frequency and water depth, for the reference's depth check.
pub(super) fn job_depths(rc: &RadiationCase) -> Vec<crate::case::JobDepth> {
    rc.jobs()
        .iter()
        .map(|j| crate::case::JobDepth {
            name: j.folder(),
            omega: j.omega,
            depth: j.tank.depth,
        })
        .collect()
}
