//! One forced job: its simulation, checkpoints and analysis into coefficients and `windows.csv`.

use super::*;

/// The force history in `dir`'s `forces.csv`.
pub(super) fn read_force_history(rc: &RadiationCase, dir: &Path) -> Result<ForceHistory> {
    Ok(history_from_table(
        &NumericCsv::read(&dir.join("forces.csv"))?,
        rc,
    )?)
}

/// Runs (or resumes) one job's simulation into `dir`: forces.csv, waves.csv (with
/// probes), energy.csv and checkpoints.
pub(super) fn simulate_job(
    rc: &RadiationCase,
    run: &coupling::RadiationRun,
    dir: &Path,
    resume: bool,
    quiet: bool,
) -> Result<Simulated> {
    let job = &run.job;
    let setup = run
        .setup(&rc.scheme, &rc.modes, rc.kinematics)
        .map_err(anyhow::Error::from)?;
    let mut sim = Simulation::new(setup).map_err(anyhow::Error::from)?;
    let mut driver = run.motion;
    let probes: Vec<f64> = rc.spec.wave_probes.clone();
    let mut series = vec![("forces.csv", force_header(rc))];
    if !probes.is_empty() {
        let mut wh = vec!["time".to_string()];
        wh.extend(probes.iter().map(|&d| wave_column(d)));
        series.push(("waves.csv", wh));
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
    // a section's budget by region too (coupling::energy_regions)
    let regions_series = run.layout.slab.map(|_| {
        series.push((
            ENERGY_REGIONS_FILE,
            std::iter::once("time".to_string())
                .chain(region_columns())
                .collect(),
        ));
        series.len() - 1
    });
    let scale = run.layout.symmetry_factor;
    let period = job.period();
    let plan = RunPlan {
        end_time: run.duration,
        vtk_interval: rc.spec.vtk_interval,
        // a tenth of the run where that is shorter than 5 periods, so that an interrupted
        // short job (the coarse barge's runs 5 periods) does not start again from nothing
        checkpoint_interval: Some(
            rc.spec
                .checkpoint_interval
                .unwrap_or((5.0 * period).min(run.duration / 10.0)),
        ),
        progress: !quiet,
        label: format!("{} {}", rc.name, job.folder()),
    };
    let mut runner = Runner::new(dir, plan, &series, &mut sim, &mut driver, resume)?;
    if resume {
        let folder = dir.file_name().unwrap_or(dir.as_os_str()).to_string_lossy();
        crate::runner::say_resumed(&folder, &sim);
    }
    let n = sim.particles().len();
    if !quiet {
        eprintln!(
            "{}: {n} particles, λ = {:.2} m, depth {} m, draft {} m, {:.1} s ({:.1} periods); steady window {:.1}–{:.1} s{}",
            job.folder(),
            run.layout.wavelength,
            run.layout.depth,
            run.layout.draft,
            run.duration,
            run.duration / period,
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
        );
    }
    let layout = run.layout.clone();
    let probe_x: Vec<f64> = probes
        .iter()
        .map(|d| layout.hull_hi[0] + d * layout.wavelength)
        .collect();
    let probe_y = if layout.slab.is_some() {
        0.5 * layout.dx
    } else {
        0.5 * (layout.hull_lo[1] + layout.hull_hi[1])
    };
    let probe_dt = period / 40.0;
    let mut phase_average = rc
        .spec
        .phase_average
        .as_ref()
        .map(|spec| crate::commands::phase_average::start(spec, run, dir, resume))
        .transpose()?;
    let summary = crate::runner::run(&mut runner, &mut sim, &mut driver, &mut |info, sim, rec| {
        if let Some(pa) = phase_average.as_mut() {
            crate::commands::phase_average::sample(
                pa,
                sim,
                info.time,
                info.time + info.dt,
                run.steady,
                dir,
            )?;
        }
        let f = run.whole_body(&info.body_forces);
        let k = &info.body_kinematics;
        let mut row = vec![info.time, k.q[0], k.qdot[0]];
        row.extend(f);
        rec.row(0, &row)?;
        if !probe_x.is_empty() && crossed(info.time, info.time + info.dt, probe_dt) {
            let c = &sim.constants;
            let snap = sim.snapshot();
            let zr = [layout.depth - layout.draft, layout.depth + layout.draft];
            let mut w = vec![info.time + info.dt];
            w.extend(probe_x.iter().map(|&x| {
                snap.surface_elevation(&c.kernel, x, probe_y, zr)
                    .unwrap_or(f64::NAN)
            }));
            rec.row(1, &w)?;
        }
        if crossed(info.time, info.time + info.dt, probe_dt) {
            let e = sim.fluid_energy();
            // the tank frame's still surface is at z = depth
            let n = REGIONS.len();
            let region_of = |p: &[f64; 3]| section_region(&layout, p).unwrap_or(0);
            let by_region = sim
                .dissipation_by_region(Some(layout.depth), n, &region_of)
                .map_err(anyhow::Error::from)?;
            let d = by_region
                .iter()
                .fold(fluid_sph::Dissipation::default(), |a, b| {
                    fluid_sph::Dissipation {
                        artificial_viscosity: a.artificial_viscosity + b.artificial_viscosity,
                        laminar_viscosity: a.laminar_viscosity + b.laminar_viscosity,
                        density_diffusion: a.density_diffusion + b.density_diffusion,
                        density_diffusion_hydrostatic: a.density_diffusion_hydrostatic
                            + b.density_diffusion_hydrostatic,
                        body_compression: a.body_compression + b.body_compression,
                        wall_compression: a.wall_compression + b.wall_compression,
                    }
                });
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
        }
        Ok(())
    })?;
    if let Some(pa) = &phase_average {
        crate::commands::phase_average::write_outputs(pa, &run.layout, dir)?;
    }
    Ok(Simulated {
        particles: n,
        steps: sim.steps(),
        wall_seconds: summary.wall_seconds,
        scheme: Some(scheme_record(rc)?),
        hull: Some(hull_record(rc)?),
    })
}

/// Runs (or resumes) one job into its folder under `out` and analyses it (first the
/// frequency's rest run, with `radiation.rest_run`).
pub fn run_job(
    rc: &RadiationCase,
    job: &Job,
    out: &Path,
    resume: bool,
    quiet: bool,
) -> Result<JobReport> {
    let run = rc.run_for(job)?;
    let rest = if rc.spec.rest_run {
        Some(ensure_rest_run(rc, job, out, quiet)?)
    } else {
        None
    };
    // an old result is not left beside a new run's files, should that run stop early
    let result_json = job_dir(out, job).join("result.json");
    if result_json.exists() {
        std::fs::remove_file(&result_json)
            .with_context(|| format!("removing {}", result_json.display()))?;
    }
    let sim = simulate_job(rc, &run, &job_dir(out, job), resume, quiet)?;
    let report = analyse_job(rc, &run, out, sim, rest.as_ref())?;
    if !quiet {
        print_report(&report);
    }
    Ok(report)
}
