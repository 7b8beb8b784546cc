//! `hydroelastic simulate <case>`: a fluid-only run (tanks, dam breaks, particle
//! lists) with ParaView output, probes, checkpoints and resume.

use std::path::Path;

use anyhow::Result;

use crate::case::{Case, FluidTables, RunSpec};
use crate::runner::{RunPlan, Runner};
use coupling::runner::crossed;
use fluid_sph::cost::{RunEstimate, Space};
use fluid_sph::{AtRest, Simulation};

/// `hydroelastic check` of a fluid-only case: its particles as `simulate` would lay them
/// out, the scheme's speed of sound, time step and steps over the run, the memory, and
/// the run time at this machine's measured rate of the scheme.
pub fn check(case: &Case) -> Result<()> {
    let (run, _, setup) = set_up(case)?;
    let parts = &setup.particles;
    let fluid = parts.count(fluid_sph::Kind::Fluid);
    let space = match setup.scheme.dimensions() {
        fluid_sph::Dimensions::Two => Space::Plane,
        fluid_sph::Dimensions::Three => Space::ThreeD,
    };
    let mut rates = crate::commands::radiation::Rates::new(&setup.scheme);
    let e = RunEstimate::new(
        &setup.scheme,
        setup.water_depth,
        parts.len(),
        run.duration,
        rates.of(space).as_ref(),
    );
    println!(
        "fluid-only case (`simulate`), {}: {} particles ({fluid} fluid, {} boundary), water {:.3} m deep",
        space.describe(),
        parts.len(),
        parts.len() - fluid,
        setup.water_depth
    );
    println!(
        "c0 {:.2} m/s, dt {:.3e} s, {:.0} steps over {} s, memory {:.1}M, est. time {}",
        e.c0,
        e.dt,
        e.steps,
        run.duration,
        e.memory / 1e6,
        e.seconds
            .map_or("unknown".into(), crate::progress::human_duration)
    );
    for line in rates.describe() {
        println!("{line}");
    }
    if let Some(w) = setup.scheme.fixed_step_warning(setup.water_depth) {
        println!("{w}");
    }
    println!("the case is consistent");
    Ok(())
}

/// The case's `[run]`, its fluid tables and the solver set-up they make, refused first
/// where its particles would not fit in the machine's memory.
fn set_up(case: &Case) -> Result<(RunSpec, FluidTables, fluid_sph::Setup)> {
    let scheme = case.fluid()?;
    let run = case.run()?.clone();
    let tables = case.fluid_tables();
    if let Some(why) = case.memory_problem(tables.estimated_particles(scheme.dx)) {
        anyhow::bail!("the case does not fit: {why}");
    }
    let setup = tables.setup(scheme, &case.base_dir())?;
    Ok((run, tables, setup))
}

/// Runs the case into `out`.
pub fn run(case: &Case, out: &Path, resume: bool, quiet: bool) -> Result<()> {
    let (run, tables, setup) = set_up(case)?;
    let mut sim = Simulation::new(setup).map_err(anyhow::Error::from)?;
    let mut driver = AtRest(0);
    let mut header = vec!["time".to_string()];
    header.extend(
        tables
            .pressure_probes
            .iter()
            .map(|p| format!("p_{}", p.name)),
    );
    header.extend(
        tables
            .surface_gauges
            .iter()
            .map(|g| format!("eta_{}", g.name)),
    );
    let with_probes = header.len() > 1;
    let series: Vec<(&str, Vec<String>)> = if with_probes {
        vec![("probes.csv", header)]
    } else {
        vec![]
    };
    let plan = RunPlan {
        end_time: run.duration,
        vtk_interval: run.vtk_interval,
        checkpoint_interval: run.checkpoint_interval,
        progress: !quiet,
        label: case.stem(),
    };
    let mut runner = Runner::new(out, plan, &series, &mut sim, &mut driver, resume)?;
    if resume {
        crate::runner::say_resumed(&case.stem(), &sim);
    }
    if !quiet {
        let c = &sim.constants;
        eprintln!(
            "{}: {} particles, h = {:.4} m, c0 = {:.2} m/s, until t = {} s; output in {}",
            case.stem(),
            sim.particles().len(),
            c.h,
            c.eos.c0,
            run.duration,
            out.display()
        );
    }
    let probe_dt = run.probe_interval;
    let summary = crate::runner::run(&mut runner, &mut sim, &mut driver, &mut |info, sim, rec| {
        if !with_probes {
            return Ok(());
        }
        let t1 = info.time + info.dt;
        if probe_dt.is_none_or(|dt| crossed(info.time, t1, dt)) {
            let c = &sim.constants;
            let snap = sim.snapshot();
            let mut row = vec![t1];
            row.extend(
                tables
                    .pressure_probes
                    .iter()
                    .map(|p| snap.pressure_at(&c.kernel, p.at).unwrap_or(f64::NAN)),
            );
            row.extend(tables.surface_gauges.iter().map(|g| {
                snap.surface_elevation(&c.kernel, g.at[0], g.at[1], g.z_range)
                    .unwrap_or(f64::NAN)
            }));
            rec.row(0, &row)?;
        }
        Ok(())
    })?;
    {
        println!(
            "{}: {} steps to t = {:.4} s in {:.1} s wall, {:.3e} particle-steps/s",
            case.stem(),
            summary.steps,
            sim.time(),
            summary.wall_seconds,
            summary.particle_steps_per_second
        );
    }
    Ok(())
}
