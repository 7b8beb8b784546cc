//! `hydroelastic couple <case>`: a two-way coupled run. The body floats in the case's
//! tank and moves through its modal equations (coupling::modal); the run writes
//! `coupled.csv` (t, q_r, q̇_r, F_r per mode, structural energy and the work done),
//! a plot of q_r(t), checkpoints, and `summary.json` with the period and logarithmic
//! decrement of each free mode.

use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

use anyhow::{Context, Result, bail};

use crate::case::Case;
use crate::plot::{Chart, Series, Style, write_chart};
use crate::runner::{RunPlan, Runner};
use coupling::coupled_run::{
    CoupledPlan, SharedStructure, plan, record_row, rest_force_of_record, summarise,
};
pub use coupling::coupled_run::{CoupledSummary, decay_of_record};
use coupling::numeric_csv::NumericCsv;
use fluid_sph::{Kind, Simulation};

/// `hydroelastic check` of a coupled case: particle counts, h, c₀, time step, steps,
/// memory and run-time estimates, the modes' masses and stiffnesses, and weight against
/// buoyancy (an error when they differ by more than 1 %: the body would not float at
/// its draft and the case says so rather than settling somewhere else).
pub fn check(case: &Case) -> Result<()> {
    let p = plan(case)?;
    if let Some(d) = &case.description {
        println!("{d}");
    }
    let dx = p.scheme.dx;
    let h = p.scheme.h_coefficient * dx;
    let l = &p.layout;
    let (nf, nw, nb) = l.particle_counts();
    let nf = if p.spec.vacuum { 0 } else { nf };
    let n = nf + nw + nb;
    let mut rates = crate::commands::radiation::Rates::new(&p.scheme);
    let e = fluid_sph::cost::RunEstimate::new(
        &p.scheme,
        l.depth,
        n,
        p.spec.duration,
        rates.of(l.space()).as_ref(),
    );
    let (c0, dt, steps) = (e.c0, e.dt, e.steps);
    println!(
        "{}: dx = {dx} m, h = {h:.4} m, c0 = {c0:.1} m/s, depth {:.2} m, tank {:.1} × {:.1} m; {nf} fluid and {} wall and body particles; dt ≈ {dt:.2e} s, {steps:.0} steps over {} s (release at {} s)",
        case.stem(),
        l.depth,
        l.tank_hi[0] - l.tank_lo[0],
        l.tank_hi[1] - l.tank_lo[1],
        nw + nb,
        p.spec.duration,
        p.spec.release_time
    );
    if let Some(line) = super::settling_line(&p.scheme) {
        println!("{line}");
    }
    if p.spec.rest_run {
        println!(
            "rest run: the case with every mode held runs first (into rest/); its forces' change since the release, averaged over {:.2} s, is taken out of the fluid force",
            p.spec.rest_window()
        );
    }
    println!(
        "memory ≈ {:.1} MB, run time ≈ {}",
        e.memory / 1e6,
        e.seconds
            .map_or("unknown".into(), crate::progress::human_duration)
    );
    for line in rates.describe() {
        println!("{line}");
    }
    if let Some(w) = p.scheme.fixed_step_warning(l.depth) {
        println!("{w}");
    }
    println!("{:<8} {:>12} {:>12} {:>10}", "mode", "m_r", "k_r", "ω_dry");
    for (r, m) in p.st.modes.iter().enumerate() {
        let state = &p.spec.modes[&m.name];
        println!(
            "{:<8} {:>12.4e} {:>12.4e} {:>10.5}{}",
            m.name,
            p.st.mass[r],
            p.st.stiffness[r],
            (p.st.stiffness[r] / p.st.mass[r]).sqrt(),
            if state.held { "  (held)" } else { "" }
        );
    }
    if p.spec.vacuum {
        println!("in vacuum: no fluid, no buoyancy");
        println!("the case is consistent");
        return Ok(());
    }
    println!("{}", fluid_sph::gpu::resident::describe_gpu_form(&p.scheme));
    if let Some(gpus) = fluid_sph::gpu::describe_gpus(p.scheme.backend) {
        println!("{gpus}");
    }
    let mismatch = p.weight_mismatch();
    println!(
        "weight {:.5e} N, buoyancy at the draft {:.5e} N ({:+.2}%)",
        p.st.total_weight,
        p.buoyancy,
        100.0 * mismatch
    );
    if mismatch.abs() > 0.01 {
        bail!(
            "the case is inconsistent: the weight differs from the buoyancy at the draft by {:+.2}% (more than 1 %): the body would settle to another draft (beam.mass_per_length or coupled.section_mass against hull.draft)",
            100.0 * mismatch
        );
    }
    println!("the case is consistent");
    Ok(())
}

/// Builds the structure's coordinates and the tank, and runs the case into `out`.
pub fn run(case: &Case, out: &Path, resume: bool, quiet: bool) -> Result<CoupledSummary> {
    // the case is checked before its rest run takes its time
    let p: CoupledPlan = plan(case)?;
    let (spec, st) = (&p.spec, &p.st);
    let mode_names: Vec<&str> = st.modes.iter().map(|m| m.name.as_str()).collect();
    let rest = rest_run(case, out, resume, quiet, &mode_names)?;
    let mut setup = p
        .layout
        .build(&p.scheme, &st.modes, &st.modes, p.kinematics)
        .map_err(anyhow::Error::from)?;
    if spec.vacuum {
        let kinds = setup.particles.kind.clone();
        setup.particles.retain(|i| kinds[i] != Kind::Fluid);
    }
    if !quiet && !spec.vacuum {
        println!(
            "weight {:.5e} N, buoyancy at the draft {:.5e} N ({:+.2}%): the body {}",
            st.total_weight,
            p.buoyancy,
            100.0 * p.weight_mismatch(),
            if p.weight_mismatch().abs() < 0.01 {
                "floats at its draft"
            } else {
                "will settle to another draft"
            }
        );
    }
    let with_rest = rest.is_some();
    let structure = Rc::new(RefCell::new(p.modal_structure(rest)?));
    let mut driver = SharedStructure(structure.clone());
    let mut sim = Simulation::new(setup).map_err(anyhow::Error::from)?;
    let names: Vec<String> = p.st.modes.iter().map(|m| m.name.clone()).collect();
    let header = p.record_header(with_rest);
    let plan = RunPlan {
        end_time: spec.duration,
        vtk_interval: spec.vtk_interval,
        checkpoint_interval: Some(spec.checkpoint_interval.unwrap_or(spec.duration / 10.0)),
        progress: !quiet,
        label: format!("{} coupled", case.stem()),
    };
    let mut runner = Runner::new(
        out,
        plan,
        &[("coupled.csv", header)],
        &mut sim,
        &mut driver,
        resume,
    )?;
    if resume {
        crate::runner::say_resumed(&case.stem(), &sim);
    }
    // structural energy at the release (also after a resume)
    let e0 = structure.borrow().initial_energy();
    let n_particles = sim.particles().len();
    if !quiet {
        println!(
            "{}: {n_particles} particles{}, modes {}, {} s",
            case.stem(),
            if spec.vacuum {
                " (vacuum: no fluid)"
            } else {
                ""
            },
            names.join(", "),
            spec.duration
        );
    }
    let shared = structure.clone();
    let result = crate::runner::run(
        &mut runner,
        &mut sim,
        &mut driver,
        &mut |info, _sim, rec| {
            let s = shared.borrow();
            if let Some(msg) = s.failure() {
                bail!("{msg}");
            }
            Ok(rec.row(0, &record_row(&s, info.time + info.dt, with_rest))?)
        },
    );
    result?;
    // analysis of the record from the release on
    let mut table = NumericCsv::read(&out.join("coupled.csv"))?;
    table.drop_before(spec.release_time)?;
    let report = summarise(
        &p,
        &structure.borrow(),
        &table,
        e0,
        n_particles,
        sim.steps(),
    )?;
    let t = table.column("time")?;
    let chart_series = structure
        .borrow()
        .dofs
        .iter()
        .map(|d| {
            Ok(Series {
                name: format!("q_{}", d.name),
                points: t
                    .iter()
                    .zip(table.column(&format!("q_{}", d.name))?)
                    .map(|(a, b)| (*a, *b))
                    .step_by(10)
                    .collect(),
                style: Style::Line,
                errors: Vec::new(),
            })
        })
        .collect::<Result<Vec<Series>>>()?;
    std::fs::create_dir_all(out.join("plots"))
        .with_context(|| format!("cannot create the folder {}", out.join("plots").display()))?;
    write_chart(
        &out.join("plots").join("q.png"),
        &Chart {
            title: format!("{}: generalised coordinates", case.stem()),
            x_label: "t (s)".into(),
            y_label: "q_r".into(),
            note: String::new(),
            series: chart_series,
        },
    )?;
    fluid_sph::files::write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&report)?.as_bytes(),
    )?;
    if !quiet {
        print_summary(&report);
    }
    Ok(report)
}

/// Folder of a coupled run's rest run (`coupled.rest_run`), inside its output folder.
pub const REST_FOLDER: &str = "rest";

/// With `coupled.rest_run`: runs the case's rest twin (every mode held) into
/// `out/rest/`, or reuses a finished one when the run resumes, and returns the change of
/// its forces since the release, smoothed ([`coupling::rest_force`]), for the case's
/// `modes` in their order (read from its `F_<mode>` columns).
fn rest_run(
    case: &Case,
    out: &Path,
    resume: bool,
    quiet: bool,
    modes: &[&str],
) -> Result<Option<coupling::rest_force::RestForce>> {
    let Some(spec) = case.coupled.as_ref().filter(|s| s.rest_run) else {
        return Ok(None);
    };
    let dir = out.join(REST_FOLDER);
    let finished =
        crate::runner::finished_record::<CoupledSummary>(&dir.join("summary.json"))?.is_some();
    if !(resume && finished) {
        let mut twin = case.clone();
        twin.coupled = Some(spec.rest_twin());
        if !quiet {
            println!(
                "rest run (every mode held, the tank's own forces) into {}",
                dir.display()
            );
        }
        let resume_rest = resume && dir.join(crate::runner::CHECKPOINT).exists();
        run(&twin, &dir, resume_rest, true).context("the rest run (coupled.rest_run)")?;
    } else if !quiet {
        println!(
            "rest run: finished before, read back from {}",
            dir.display()
        );
    }
    Ok(Some(rest_force_of_record(&dir, modes, spec)?))
}

fn print_summary(r: &CoupledSummary) {
    println!(
        "{:<8} {:>12} {:>12} {:>10} {:>10} {:>10} {:>16}",
        "mode", "m_r", "k_r", "ω_dry", "ω_meas", "T_meas", "log dec"
    );
    for m in &r.modes {
        let (w, tp, ld) = match m.decay {
            Some(d) => (
                format!("{:.5}", 2.0 * std::f64::consts::PI / d.period),
                format!("{:.4}", d.period),
                with_error(d.log_decrement, d.log_decrement_error),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        println!(
            "{:<8} {:>12.4e} {:>12.4e} {:>10.5} {:>10} {:>10} {:>16}",
            m.name, m.mass, m.stiffness, m.dry_omega, w, tp, ld
        );
    }
    println!(
        "energy: structural change {:.5e} J, work by fluid + gravity + forcing + stabilisation − damping {:.5e} J",
        r.energy_change, r.work_balance
    );
}

/// A decrement with its standard error when the decay analysis has one: "0.0434 ± 0.1124".
pub(crate) fn with_error(value: f64, error: Option<f64>) -> String {
    match error {
        Some(e) => format!("{value:.4} ± {e:.4}"),
        None => format!("{value:.4}"),
    }
}
