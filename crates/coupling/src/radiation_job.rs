//! One forced job's simulation (§2.5): the body driven in its mode at ω, the
//! generalised forces on every mode recorded each step into `forces.csv`, the wave
//! probes' elevations into `waves.csv`, the energy budget into `energy.csv` (and by
//! region, for a section, into `energy_regions.csv`), the phase average where the case
//! asks for one, checkpoints as the run goes and resuming from them. The job's
//! analysis into coefficients is [`crate::job_analysis`].

use std::path::{Path, PathBuf};

use fluid_sph::{Dissipation, Simulation};

use crate::CouplingError;
use crate::energy_budget::{
    COMPRESSION_COLUMNS, DIFFUSION_HYDROSTATIC_COLUMN, DISSIPATION_COLUMNS, ENERGY_REGIONS_FILE,
    region_columns,
};
use crate::energy_regions::{REGIONS, section_region};
use crate::forcing::ForcedMotion;
use crate::job_analysis::{Simulated, scheme_record};
use crate::job_record::{force_header, wave_column};
use crate::phase_average::PhaseAverage;
use crate::radiation::RadiationRun;
use crate::radiation_case::RadiationCase;
use crate::runner::{RunPlan, RunProgress, Runner, crossed};

/// Probe and energy samples per period.
const SAMPLES_PER_PERIOD: f64 = 40.0;

/// A job's simulation set up in its folder (resumed from its checkpoint where asked),
/// ready to run.
pub struct JobSimulation<'a> {
    rc: &'a RadiationCase,
    run: &'a RadiationRun,
    dir: PathBuf,
    sim: Simulation,
    driver: ForcedMotion,
    runner: Runner,
    phase_average: Option<PhaseAverage>,
    /// Index of `energy.csv` among the runner's series, and of `energy_regions.csv`.
    energy_series: usize,
    regions_series: Option<usize>,
}

impl<'a> JobSimulation<'a> {
    /// Lays out the job's tank and body, prepares its series in `dir` and, with
    /// `resume`, loads its checkpoint. `progress` turns the runner's progress
    /// reports on.
    pub fn new(
        rc: &'a RadiationCase,
        run: &'a RadiationRun,
        dir: &Path,
        resume: bool,
        progress: bool,
    ) -> Result<Self, CouplingError> {
        let job = &run.job;
        let setup = run.setup(&rc.scheme, &rc.modes, rc.kinematics)?;
        let mut sim = Simulation::new(setup)?;
        let mut driver = run.motion;
        let mut series = vec![("forces.csv", force_header(rc))];
        if !rc.spec.wave_probes.is_empty() {
            let mut header = vec!["time".to_string()];
            header.extend(rc.spec.wave_probes.iter().map(|&d| wave_column(d)));
            series.push(("waves.csv", header));
        }
        let energy_series = series.len();
        series.push((
            "energy.csv",
            ["time", "kinetic", "potential", "elastic"]
                .into_iter()
                .chain(DISSIPATION_COLUMNS)
                .chain(COMPRESSION_COLUMNS)
                .chain([DIFFUSION_HYDROSTATIC_COLUMN])
                .map(String::from)
                .collect(),
        ));
        // a section's budget by region too (crate::energy_regions)
        let regions_series = run.layout.slab.map(|_| {
            series.push((
                ENERGY_REGIONS_FILE,
                std::iter::once("time".to_string())
                    .chain(region_columns())
                    .collect(),
            ));
            series.len() - 1
        });
        let period = job.period();
        let plan = RunPlan {
            end_time: run.duration,
            vtk_interval: rc.spec.vtk_interval,
            // a tenth of the run where that is shorter than 5 periods, so that an
            // interrupted short job (the coarse barge's runs 5 periods) does not start
            // again from nothing
            checkpoint_interval: Some(
                rc.spec
                    .checkpoint_interval
                    .unwrap_or((5.0 * period).min(run.duration / 10.0)),
            ),
            progress,
            label: format!("{} {}", rc.name, job.folder()),
        };
        let runner = Runner::new(dir, plan, &series, &mut sim, &mut driver, resume)?;
        let phase_average = match &rc.spec.phase_average {
            Some(spec) => {
                let fresh = PhaseAverage::of_run(spec, run);
                Some(PhaseAverage::resume_or(fresh, dir, resume)?)
            }
            None => None,
        };
        Ok(Self {
            rc,
            run,
            dir: dir.to_path_buf(),
            sim,
            driver,
            runner,
            phase_average,
            energy_series,
            regions_series,
        })
    }

    /// The simulation as set up (or resumed).
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The runner (its plan and output folder).
    pub fn runner(&self) -> &Runner {
        &self.runner
    }

    /// One line on the job: particles, wavelength, depth, draft, duration and the
    /// steady window (and whether it reaches past the far walls' reflection).
    pub fn describe(&self) -> String {
        let (run, job) = (self.run, &self.run.job);
        format!(
            "{}: {} particles, λ = {:.2} m, depth {} m, draft {} m, {:.1} s ({:.1} periods); steady window {:.1}–{:.1} s{}",
            job.folder(),
            self.sim.particles().len(),
            run.layout.wavelength,
            run.layout.depth,
            run.layout.draft,
            run.duration,
            run.duration / job.period(),
            run.steady.0,
            run.steady.1,
            if run.steady.1 > run.reflection_time {
                format!(
                    " (past the reflections' return at {:.1} s: accept_short_tank)",
                    run.reflection_time
                )
            } else {
                String::new()
            }
        )
    }

    /// Runs to the job's end, reporting to `progress`; returns what the analysis needs
    /// and the phase average, if the case takes one, for its outputs.
    pub fn run(
        self,
        progress: &mut dyn RunProgress,
    ) -> Result<(Simulated, Option<PhaseAverage>), CouplingError> {
        let Self {
            rc,
            run,
            dir,
            mut sim,
            mut driver,
            mut runner,
            mut phase_average,
            energy_series,
            regions_series,
        } = self;
        let layout = &run.layout;
        let scale = layout.symmetry_factor;
        let sample_dt = run.job.period() / SAMPLES_PER_PERIOD;
        let probe_x: Vec<f64> = rc
            .spec
            .wave_probes
            .iter()
            .map(|d| layout.hull_hi[0] + d * layout.wavelength)
            .collect();
        let probe_y = if layout.slab.is_some() {
            0.5 * layout.dx
        } else {
            0.5 * (layout.hull_lo[1] + layout.hull_hi[1])
        };
        let summary = runner.run(&mut sim, &mut driver, progress, &mut |info, sim, rec| {
            let (t0, t1) = (info.time, info.time + info.dt);
            if let Some(pa) = phase_average.as_mut() {
                pa.sample(sim, (t0, t1), run.steady, &dir)?;
            }
            let f = run.whole_body(&info.body_forces);
            let k = &info.body_kinematics;
            let mut row = vec![info.time, k.q[0], k.qdot[0]];
            row.extend(f);
            rec.row(0, &row)?;
            if !crossed(t0, t1, sample_dt) {
                return Ok::<(), CouplingError>(());
            }
            if !probe_x.is_empty() {
                let c = &sim.constants;
                let snap = sim.snapshot();
                let zr = [layout.depth - layout.draft, layout.depth + layout.draft];
                let mut w = vec![t1];
                w.extend(probe_x.iter().map(|&x| {
                    snap.surface_elevation(&c.kernel, x, probe_y, zr)
                        .unwrap_or(f64::NAN)
                }));
                rec.row(1, &w)?;
            }
            let e = sim.fluid_energy();
            // the tank frame's still surface is at z = depth
            let region_of = |p: &[f64; 3]| section_region(layout, p).unwrap_or(0);
            let by_region =
                sim.dissipation_by_region(Some(layout.depth), REGIONS.len(), &region_of)?;
            if let Some(k) = regions_series {
                let mut w = vec![sim.time()];
                for r in &by_region {
                    w.extend(
                        [
                            r.artificial_viscosity + r.laminar_viscosity,
                            r.density_diffusion - r.density_diffusion_hydrostatic,
                        ]
                        .map(|v| v * scale),
                    );
                }
                rec.row(k, &w)?;
            }
            let d = by_region
                .iter()
                .fold(Dissipation::default(), sum_dissipation);
            let row = [
                e.kinetic,
                e.potential,
                e.elastic,
                d.artificial_viscosity,
                d.laminar_viscosity,
                d.density_diffusion,
                d.body_compression,
                d.wall_compression,
                d.density_diffusion_hydrostatic,
            ];
            let mut w = vec![sim.time()];
            w.extend(row.iter().map(|v| v * scale));
            rec.row(energy_series, &w)?;
            Ok(())
        })?;
        let simulated = Simulated {
            particles: sim.particles().len(),
            steps: sim.steps(),
            wall_seconds: summary.wall_seconds,
            scheme: Some(scheme_record(rc)),
            hull: Some(rc.hull),
        };
        Ok((simulated, phase_average))
    }
}

/// The sum of two regions' dissipation powers, term by term.
fn sum_dissipation(a: Dissipation, b: &Dissipation) -> Dissipation {
    Dissipation {
        artificial_viscosity: a.artificial_viscosity + b.artificial_viscosity,
        laminar_viscosity: a.laminar_viscosity + b.laminar_viscosity,
        density_diffusion: a.density_diffusion + b.density_diffusion,
        density_diffusion_hydrostatic: a.density_diffusion_hydrostatic
            + b.density_diffusion_hydrostatic,
        body_compression: a.body_compression + b.body_compression,
        wall_compression: a.wall_compression + b.wall_compression,
    }
}
