//! A two-way coupled run laid out from its case and analysed from its record: the
//! retained modes' generalised masses, stiffnesses and weights (from the beam's dry
//! modes, or a section's heave mass), the tank and the lattice hull's buoyancy at its
//! draft ([`plan`]); the modal structure that moves the body through its equations
//! ([`crate::modal`]) as the solver's body driver, saved in checkpoints
//! ([`SharedStructure`]); and the period and logarithmic decrement of each free mode
//! from `coupled.csv` ([`summarise`]).

use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;

use fluid_sph::{BodyDriver, Kinematics, SchemeSpec};
use modes::{DisplacementModel, Mode};
use serde::{Deserialize, Serialize};

use crate::CouplingError;
use crate::case::{Case, Context, bail};
use crate::coupled::{CoupledSpec, Decay, decay};
use crate::dry_modes::analyse;
use crate::geometry::{SectionShape, TankLayout};
use crate::modal::{ModalDof, ModalStructure, Work};
use crate::numeric_csv::NumericCsv;
use crate::rest_force::RestForce;
use crate::runner::SavedDriver;

type Result<T> = std::result::Result<T, CouplingError>;

/// The modal structure shared between the solver (as its body driver) and the run's
/// output callback, which reads its state and its failure flag.
pub struct SharedStructure(pub Rc<RefCell<ModalStructure>>);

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

/// The structure's state in a checkpoint.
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
    fn load(&mut self, state: &[u8]) -> Result<()> {
        let s: SavedState = serde_json::from_slice(state)
            .map_err(|e| CouplingError::Io(format!("the coupled state in the checkpoint: {e}")))?;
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
pub struct Structural {
    /// The retained modes.
    pub modes: Vec<Mode>,
    /// Generalised masses m_r.
    pub mass: Vec<f64>,
    /// Generalised stiffnesses k_r.
    pub stiffness: Vec<f64>,
    /// Generalised weights G_r = −g ∫ m(x) w_r dx.
    pub weight: Vec<f64>,
    /// The structure's weight (N).
    pub total_weight: f64,
}

/// What a coupled case lays out before it runs: the structure, the tank and the
/// buoyancy of the lattice hull at its draft.
pub struct CoupledPlan {
    /// `[coupled]`.
    pub spec: CoupledSpec,
    /// The scheme, with the water's density and gravity.
    pub scheme: SchemeSpec,
    /// The retained modes.
    pub st: Structural,
    /// How the modes move the hull's particles.
    pub kinematics: DisplacementModel,
    /// The tank.
    pub layout: TankLayout,
    /// ρ g × the lattice hull's waterplane × draft (N).
    pub buoyancy: f64,
}

/// Lays the coupled case out; fails naming the table or key that does not fit.
pub fn plan(case: &Case) -> Result<CoupledPlan> {
    let spec: CoupledSpec = case.coupled.clone().context(
        "the case has no [coupled] table (modes, duration, design_omega, [coupled.tank])",
    )?;
    let water = case.water()?;
    let scheme = crate::section_space::settle_dimensions(
        case.scheme_with_water()?,
        spec.section_layers.is_some(),
        "coupled.section_layers",
    )?;
    let g = water.gravity;
    let hull = case.box_hull()?;
    if hull.section != SectionShape::Box {
        bail!(
            "hull.section: coupled runs take box hulls (their weight is checked against the box's buoyancy); \"circle\" is for radiation runs"
        );
    }
    if hull.bilge_radius != 0.0 {
        bail!(
            "hull.bilge_radius: coupled runs take sharp-cornered box hulls (their weight is checked against the box's buoyancy); rounded bilges are for radiation runs (got {} m)",
            hull.bilge_radius
        );
    }
    crate::geometry::validate_design(&spec.tank, &hull)?;
    if let Some(st) = scheme.settling
        && st.time > spec.release_time
    {
        bail!(
            "fluid.settling.time = {} s runs past coupled.release_time = {} s: the damping would act on the released body's motion; end the settling by the release",
            st.time,
            spec.release_time
        );
    }

    // modes, generalised mass and stiffness, weight
    let (st, kinematics) = if let Some(m) = spec.section_mass {
        spec.validate(&["heave".to_string()])?;
        (
            Structural {
                modes: vec![Mode::heave(1.0)],
                mass: vec![m],
                stiffness: vec![0.0],
                weight: vec![-g * m],
                total_weight: g * m,
            },
            DisplacementModel::Vertical,
        )
    } else {
        let cm = analyse(case)?;
        let all = cm.driving_modes().to_vec();
        let names: Vec<String> = all.iter().map(|m| m.name.clone()).collect();
        spec.validate(&names)?;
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
    }?;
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

impl CoupledPlan {
    /// The structure's weight against the lattice hull's buoyancy, less one (0 when
    /// the body floats at its draft).
    pub fn weight_mismatch(&self) -> f64 {
        self.st.total_weight / self.buoyancy - 1.0
    }

    /// The modal structure of the retained modes with the case's settings of each
    /// (damping ratio, added-mass estimate, forcing, held, initial state), released at
    /// `coupled.release_time`, less the rest run's forces where given.
    pub fn modal_structure(&self, rest: Option<RestForce>) -> Result<ModalStructure> {
        let (spec, st) = (&self.spec, &self.st);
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
                    damping: ModalDof::damping_from_ratio(
                        st.mass[r],
                        st.stiffness[r],
                        s.damping_ratio,
                    ),
                    weight: if spec.vacuum { 0.0 } else { st.weight[r] },
                    added_mass_estimate: s.added_mass_estimate,
                    forcing: s.forcing,
                    held: s.held,
                    initial_q: s.initial_q,
                    initial_qdot: s.initial_qdot,
                }
            })
            .collect();
        let mut modal = ModalStructure::new(dofs, self.layout.symmetry_factor)?
            .with_release_time(spec.release_time);
        if let Some(r) = rest {
            modal = modal.with_rest_force(r);
        }
        Ok(modal)
    }

    /// The columns of `coupled.csv`: time, q_r, q̇_r and F_r per mode, the structural
    /// energy and the work by each force, and with a rest run its forces F_rest_r.
    pub fn record_header(&self, with_rest: bool) -> Vec<String> {
        let names: Vec<&str> = self.st.modes.iter().map(|m| m.name.as_str()).collect();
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
        header
    }
}

/// One row of `coupled.csv` at time `t` from the structure's state
/// ([`CoupledPlan::record_header`]'s columns).
pub fn record_row(s: &ModalStructure, t: f64, with_rest: bool) -> Vec<f64> {
    let k = s.kinematics();
    let f = s.last_forces();
    let mut row = vec![t];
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
        row.extend((0..f.len()).map(|r| s.rest_force(r, t)));
    }
    row
}

/// The decay analysis of a coupled record from the release on: the provisional mean
/// over its last fifth, extremes down to 5 % of the first.
pub fn decay_of_record(t: &[f64], q: &[f64], duration: f64) -> Option<Decay> {
    decay(t, q, 0.2 * duration, 0.05)
}

/// The run's summary from its record `coupled.csv` from the release on: each free
/// mode's period and decrement, the structural energy's change since `initial_energy`
/// and the work balance.
pub fn summarise(
    plan: &CoupledPlan,
    structure: &ModalStructure,
    table: &NumericCsv,
    initial_energy: f64,
    particles: usize,
    steps: u64,
) -> Result<CoupledSummary> {
    let t = table.column("time")?;
    let mut modes = Vec::new();
    for d in &structure.dofs {
        let q = table.column(&format!("q_{}", d.name))?;
        let dec = if d.held {
            None
        } else {
            decay_of_record(t, q, plan.spec.duration)
        };
        modes.push(ModeSummary {
            name: d.name.clone(),
            mass: d.mass,
            stiffness: d.stiffness,
            dry_omega: (d.stiffness / d.mass).sqrt(),
            decay: dec,
            measured_omega: dec.map(|x| 2.0 * std::f64::consts::PI / x.period),
        });
    }
    let last =
        |name: &str| -> Result<f64> { Ok(table.column(name)?.last().copied().unwrap_or(0.0)) };
    let energy_change = last("energy")? - initial_energy;
    let work_balance = last("work_fluid")? + last("work_weight")? + last("work_external")?
        - last("work_damping")?
        + last("work_added_mass_correction")?;
    Ok(CoupledSummary {
        modes,
        weight: plan.st.total_weight,
        buoyancy: plan.buoyancy,
        energy_change,
        work_balance,
        particles,
        steps,
    })
}

/// The rest run's forces for `modes` (its `F_<mode>` columns of `dir/coupled.csv`), as
/// their change since the release smoothed over `coupled.rest_window`
/// ([`crate::rest_force`]); refused where the record ends before the run would.
pub fn rest_force_of_record(dir: &Path, modes: &[&str], spec: &CoupledSpec) -> Result<RestForce> {
    let table = NumericCsv::read(&dir.join("coupled.csv"))?;
    let forces = modes
        .iter()
        .map(|name| Ok(table.column(&format!("F_{name}"))?.to_vec()))
        .collect::<Result<Vec<Vec<f64>>>>()?;
    let rest = RestForce::new(
        table.column("time")?,
        &forces,
        spec.release_time,
        spec.rest_window(),
    )
    .context("the rest run's record (rest/coupled.csv)")?;
    if rest.end() < spec.duration - spec.rest_window() {
        bail!(
            "the rest run's record ends at {:.3} s, before the run's {} s: run again without --resume",
            rest.end(),
            spec.duration
        );
    }
    Ok(rest)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The free heave decay of the 2-D box: its section mass floats at the draft on
    /// the lattice, its record has time, q, q̇, F, energy and five works, and a record
    /// of a known damped oscillation after the release is summarised to its period and
    /// decrement.
    #[test]
    fn the_heave_decay_is_laid_out_and_a_known_record_summarised() {
        let case = Case::parse(include_str!("../../../cases/heave-decay.toml")).unwrap();
        let p = plan(&case).unwrap();
        assert!(p.weight_mismatch().abs() < 0.01, "{}", p.weight_mismatch());
        let header = p.record_header(false);
        assert_eq!(header.len(), 1 + 3 + 6);
        assert_eq!(&header[..4], ["time", "q_heave", "qdot_heave", "F_heave"]);
        assert_eq!(p.record_header(true).last().unwrap(), "F_rest_heave");
        let structure = p.modal_structure(None).unwrap();
        // q = 0.1 e^(−δ t / T) cos(2π t / T) from the release on, T = 2.5 s, δ = 0.3
        let (period, delta) = (2.5, 0.3);
        let dir = std::env::temp_dir().join(format!("coupled-summary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut text = header.join(",") + "\n";
        let n = 1200;
        for i in 0..=n {
            let t =
                p.spec.release_time + (p.spec.duration - p.spec.release_time) * i as f64 / n as f64;
            let s = t - p.spec.release_time;
            let q =
                0.1 * (-delta * s / period).exp() * (2.0 * std::f64::consts::PI * s / period).cos();
            let mut row = vec![t, q, 0.0, 0.0, 5.0, 2.0, 1.0, 0.5, 0.25, 0.125];
            row.truncate(header.len());
            text += &(row
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(",")
                + "\n");
        }
        let path = dir.join("coupled.csv");
        std::fs::write(&path, text).unwrap();
        let table = NumericCsv::read(&path).unwrap();
        let summary = summarise(&p, &structure, &table, 4.0, 10, 20).unwrap();
        let heave = &summary.modes[0];
        let decay = heave.decay.expect("the record oscillates");
        assert!((decay.period - period).abs() < 0.01 * period, "{decay:?}");
        assert!(
            (decay.log_decrement - delta).abs() < 0.03 * delta,
            "{decay:?}"
        );
        assert_eq!(summary.energy_change, 1.0);
        // fluid + weight + external − damping + correction = 2 + 1 + 0.5 − 0.25 + 0.125
        assert_eq!(summary.work_balance, 3.375);
        assert_eq!((summary.particles, summary.steps), (10, 20));
        std::fs::remove_dir_all(&dir).ok();
    }
}
