//! `hydroelastic couple <case>`: a two-way coupled run. The body floats in the case's
//! tank and moves through its modal equations (coupling::modal); the run writes
//! `coupled.csv` (t, q_r, q̇_r, F_r per mode, structural energy and the work done),
//! a plot of q_r(t), checkpoints, and `summary.json` with the period and logarithmic
//! decrement of each free mode.

use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::case::Case;
use crate::plot::{Chart, Series, Style, write_chart};
use crate::runner::{RunPlan, Runner, SavedDriver};
use coupling::coupled::{Decay, decay};
use coupling::dry_modes::analyse;
use coupling::modal::Work;
use coupling::numeric_csv::NumericCsv;
use coupling::{CoupledSpec, ModalDof, ModalStructure, TankLayout};
use fluid_sph::{BodyDriver, Kind, Kinematics, Simulation};
use modes::Mode;

/// The structure shared between the solver (as its body driver) and the run's
/// output callback, which reads its state and its failure flag.
struct SharedStructure(Rc<RefCell<ModalStructure>>);

impl BodyDriver for SharedStructure {
    fn start(&mut self, t: f64) -> Kinematics {
        self.0.borrow_mut().start(t)
    }
    fn half_step(&mut self, t: f64, dt: f64, forces: &[f64]) -> Kinematics {
        self.0.borrow_mut().half_step(t, dt, forces)
    }
    fn full_step(&mut self, t: f64, dt: f64, forces: &[f64]) -> Kinematics {
        self.0.borrow_mut().full_step(t, dt, forces)
    }
}

#[derive(Serialize, Deserialize)]
struct SavedState {
    q: Vec<f64>,
    qdot: Vec<f64>,
    accel: Vec<f64>,
    work: Work,
}

impl SavedDriver for SharedStructure {
    fn save(&self) -> Vec<u8> {
        let (q, qdot, accel, work) = self.0.borrow().state();
        serde_json::to_vec(&SavedState {
            q,
            qdot,
            accel,
            work,
        })
        .expect("the state serialises")
    }
    fn load(&mut self, state: &[u8]) -> std::result::Result<(), coupling::CouplingError> {
        let s: SavedState = serde_json::from_slice(state).map_err(|e| {
            coupling::CouplingError::Io(format!("the coupled state in the checkpoint: {e}"))
        })?;
        self.0.borrow_mut().set_state(s.q, s.qdot, s.accel, s.work);
        Ok(())
    }
}

/// One mode's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ModeSummary {
    /// Mode name.
    pub name: String,
    /// Generalised mass.
    pub mass: f64,
    /// Generalised stiffness.
    pub stiffness: f64,
    /// Dry natural frequency √(k/m) (rad/s), 0 for rigid modes.
    pub dry_omega: f64,
    /// Period and decrement of the free response, if it oscillated.
    pub decay: Option<Decay>,
    /// 2π / measured period.
    pub measured_omega: Option<f64>,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CoupledSummary {
    /// Per mode.
    pub modes: Vec<ModeSummary>,
    /// Weight of the structure (N, whole body or per metre for a section).
    pub weight: f64,
    /// Buoyancy at the draft on the particle lattice (N).
    pub buoyancy: f64,
    /// Structural energy at the end minus at the start (J).
    pub energy_change: f64,
    /// Work by fluid, gravity, external forces and the added-mass stabilisation's
    /// lagged term, less structural damping (J).
    pub work_balance: f64,
    /// Particles, steps.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
}

/// Modal masses, stiffnesses and generalised weights of the retained modes.
struct Structural {
    modes: Vec<Mode>,
    mass: Vec<f64>,
    stiffness: Vec<f64>,
    weight: Vec<f64>,
    total_weight: f64,
}

/// What a coupled case lays out before it runs: the structure, the tank and the
/// buoyancy of the lattice hull at its draft.
struct CoupledPlan {
    spec: CoupledSpec,
    scheme: fluid_sph::SchemeSpec,
    st: Structural,
    kinematics: modes::DisplacementModel,
    layout: TankLayout,
    buoyancy: f64,
}

fn plan(case: &Case) -> Result<CoupledPlan> {
    let spec: CoupledSpec = case.coupled.clone().context(
        "the case has no [coupled] table (modes, duration, design_omega, [coupled.tank])",
    )?;
    let water = case.water()?;
    let scheme = coupling::section_space::settle_dimensions(
        case.scheme_with_water()?,
        spec.section_layers.is_some(),
        "coupled.section_layers",
    )?;
    let g = water.gravity;
    let hull = case.box_hull()?;
    if hull.section != coupling::SectionShape::Box {
        anyhow::bail!(
            "hull.section: coupled runs take box hulls (their weight is checked against the box's buoyancy); \"circle\" is for radiation runs"
        );
    }
    if hull.bilge_radius != 0.0 {
        anyhow::bail!(
            "hull.bilge_radius: coupled runs take sharp-cornered box hulls (their weight is checked against the box's buoyancy); rounded bilges are for radiation runs (got {} m)",
            hull.bilge_radius
        );
    }
    coupling::geometry::validate_design(&spec.tank, &hull).map_err(anyhow::Error::from)?;
    if let Some(st) = scheme.settling
        && st.time > spec.release_time
    {
        anyhow::bail!(
            "fluid.settling.time = {} s runs past coupled.release_time = {} s: the damping would act on the released body's motion; end the settling by the release",
            st.time,
            spec.release_time
        );
    }

    // modes, generalised mass and stiffness, weight
    let (st, kinematics) = if let Some(m) = spec.section_mass {
        spec.validate(&["heave".to_string()])
            .map_err(anyhow::Error::from)?;
        (
            Structural {
                modes: vec![Mode::heave(1.0)],
                mass: vec![m],
                stiffness: vec![0.0],
                weight: vec![-g * m],
                total_weight: g * m,
            },
            modes::DisplacementModel::Vertical,
        )
    } else {
        let cm = analyse(case)?;
        let all = cm.driving_modes().to_vec();
        let names: Vec<String> = all.iter().map(|m| m.name.clone()).collect();
        spec.validate(&names).map_err(anyhow::Error::from)?;
        let rep = &cm.report;
        let heave = names
            .iter()
            .position(|n| n == "heave")
            .context("the beam model gives no heave mode")?;
        let w_heave = all[heave].w(0.0);
        let mut s = Structural {
            modes: Vec::new(),
            mass: Vec::new(),
            stiffness: Vec::new(),
            weight: Vec::new(),
            total_weight: g * rep.total_mass,
        };
        for (r, m) in all.iter().enumerate() {
            if !spec.modes.contains_key(&m.name) {
                continue;
            }
            s.modes.push(m.clone());
            s.mass.push(rep.generalised_mass_matrix[r][r]);
            s.stiffness.push(rep.generalised_stiffness_matrix[r][r]);
            // G_r = −g ∫ m(x) w_r dx = −g M_{r,heave} / w_heave
            s.weight
                .push(-g * rep.generalised_mass_matrix[r][heave] / w_heave);
        }
        (s, case.modes()?.displacement_model())
    };
    let layout = match spec.section_layers {
        Some(n) => TankLayout::section(
            &hull,
            &spec.tank,
            spec.design_omega,
            g,
            scheme.dx,
            n,
            scheme.dimensions(),
        ),
        None => TankLayout::barge(&hull, &spec.tank, spec.design_omega, g, scheme.dx),
    }
    .map_err(anyhow::Error::from)?;
    // (a run in vacuum builds the fluid too, then drops it)
    let (nf, nw, nb) = layout.particle_counts();
    if let Some(why) = case.memory_problem((nf + nw + nb) as f64) {
        bail!("the coupled run does not fit: {why}");
    }
    // buoyancy of the effective (lattice) hull at its draft
    let (wl, wb) = layout.waterplane();
    let buoyancy = water.density * g * wl * wb * layout.draft;
    Ok(CoupledPlan {
        spec,
        scheme,
        st,
        kinematics,
        layout,
        buoyancy,
    })
}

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
    let mismatch = p.st.total_weight / p.buoyancy - 1.0;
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
    let CoupledPlan {
        spec,
        scheme,
        st,
        kinematics,
        layout,
        buoyancy,
    } = plan(case)?;
    let mode_names: Vec<&str> = st.modes.iter().map(|m| m.name.as_str()).collect();
    let rest = rest_run(case, out, resume, quiet, &mode_names)?;
    let mut setup = layout
        .build(&scheme, &st.modes, &st.modes, kinematics)
        .map_err(anyhow::Error::from)?;
    if spec.vacuum {
        let kinds = setup.particles.kind.clone();
        setup.particles.retain(|i| kinds[i] != Kind::Fluid);
    }
    if !quiet && !spec.vacuum {
        println!(
            "weight {:.5e} N, buoyancy at the draft {:.5e} N ({:+.2}%): the body {}",
            st.total_weight,
            buoyancy,
            100.0 * (st.total_weight / buoyancy - 1.0),
            if (st.total_weight / buoyancy - 1.0).abs() < 0.01 {
                "floats at its draft"
            } else {
                "will settle to another draft"
            }
        );
    }
    let dofs: Vec<ModalDof> = st
        .modes
        .iter()
        .enumerate()
        .map(|(r, m)| {
            let s = &spec.modes[&m.name];
            ModalDof {
                name: m.name.clone(),
                mass: st.mass[r],
                stiffness: st.stiffness[r],
                damping: ModalDof::damping_from_ratio(st.mass[r], st.stiffness[r], s.damping_ratio),
                weight: if spec.vacuum { 0.0 } else { st.weight[r] },
                added_mass_estimate: s.added_mass_estimate,
                forcing: s.forcing,
                held: s.held,
                initial_q: s.initial_q,
                initial_qdot: s.initial_qdot,
            }
        })
        .collect();
    let mut modal = ModalStructure::new(dofs, layout.symmetry_factor)
        .map_err(anyhow::Error::from)?
        .with_release_time(spec.release_time);
    let with_rest = rest.is_some();
    if let Some(r) = rest {
        modal = modal.with_rest_force(r);
    }
    let structure = Rc::new(RefCell::new(modal));
    let mut driver = SharedStructure(structure.clone());
    let mut sim = Simulation::new(setup).map_err(anyhow::Error::from)?;
    let names: Vec<String> = st.modes.iter().map(|m| m.name.clone()).collect();
    let mut header = vec!["time".to_string()];
    for n in &names {
        header.extend([format!("q_{n}"), format!("qdot_{n}"), format!("F_{n}")]);
    }
    header.extend(
        [
            "energy",
            "work_fluid",
            "work_weight",
            "work_external",
            "work_damping",
            "work_added_mass_correction",
        ]
        .map(String::from),
    );
    if with_rest {
        header.extend(names.iter().map(|n| format!("F_rest_{n}")));
    }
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
            let k = s.kinematics();
            let f = s.last_forces();
            let mut row = vec![info.time + info.dt];
            for ((q, qd), fr) in k.q.iter().zip(&k.qdot).zip(f) {
                row.extend([*q, *qd, *fr]);
            }
            let w = s.work();
            row.extend([
                s.energy(),
                w.fluid,
                w.weight,
                w.external,
                w.damping,
                w.added_mass_correction,
            ]);
            if with_rest {
                let t = info.time + info.dt;
                row.extend((0..f.len()).map(|r| s.rest_force(r, t)));
            }
            Ok(rec.row(0, &row)?)
        },
    );
    result?;
    // analysis of the whole record
    let mut table = NumericCsv::read(&out.join("coupled.csv"))?;
    // the record from the release on
    table.drop_before(spec.release_time)?;
    let t = table.column("time")?;
    let mut modes_out = Vec::new();
    let mut chart_series = Vec::new();
    let dofs = &structure.borrow().dofs;
    for d in dofs.iter() {
        let q = table.column(&format!("q_{}", d.name))?;
        let dec = if d.held {
            None
        } else {
            decay_of_record(t, q, spec.duration)
        };
        modes_out.push(ModeSummary {
            name: d.name.clone(),
            mass: d.mass,
            stiffness: d.stiffness,
            dry_omega: (d.stiffness / d.mass).sqrt(),
            decay: dec,
            measured_omega: dec.map(|x| 2.0 * std::f64::consts::PI / x.period),
        });
        chart_series.push(Series {
            name: format!("q_{}", d.name),
            points: t.iter().zip(q).map(|(a, b)| (*a, *b)).step_by(10).collect(),
            style: Style::Line,
            errors: Vec::new(),
        });
    }
    let last =
        |name: &str| -> Result<f64> { Ok(table.column(name)?.last().copied().unwrap_or(0.0)) };
    let energy_change = last("energy")? - e0;
    let work_balance = last("work_fluid")? + last("work_weight")? + last("work_external")?
        - last("work_damping")?
        + last("work_added_mass_correction")?;
    let report = CoupledSummary {
        modes: modes_out,
        weight: st.total_weight,
        buoyancy,
        energy_change,
        work_balance,
        particles: n_particles,
        steps: sim.steps(),
    };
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
    let table = NumericCsv::read(&dir.join("coupled.csv"))?;
    let forces = modes
        .iter()
        .map(|name| Ok(table.column(&format!("F_{name}"))?.to_vec()))
        .collect::<Result<Vec<Vec<f64>>>>()?;
    let rest = coupling::rest_force::RestForce::new(
        table.column("time")?,
        &forces,
        spec.release_time,
        spec.rest_window(),
    )
    .map_err(anyhow::Error::from)
    .context("the rest run's record (rest/coupled.csv)")?;
    if rest.end() < spec.duration - spec.rest_window() {
        bail!(
            "the rest run's record ends at {:.3} s, before the run's {} s: run again without --resume",
            rest.end(),
            spec.duration
        );
    }
    Ok(Some(rest))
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

/// The decay analysis of a coupled record from the release on: the provisional mean
/// over its last fifth, extremes down to 5 % of the first.
pub(crate) fn decay_of_record(t: &[f64], q: &[f64], duration: f64) -> Option<Decay> {
    decay(t, q, 0.2 * duration, 0.05)
}
