//! `hydroelastic bench section`: the cost of a 2-D section run in native 2-D against
//! the quasi-2-D periodic slab, on the built-in default case (the heaving rectangle
//! B/T = 2 at ω' = 0.8) at dx = T/4 and T/8, side by side in one process: wall-clock
//! seconds per simulated second of each, and their ratio; beside each, the wall time
//! `check` estimates for the same steps from its measured rate (`fluid_sph::cost`).

use std::time::Instant;

use anyhow::{Context, Result};

use fluid_sph::{Dimensions, Simulation};

/// One timed run: the case at one spacing in one space.
struct Timed {
    particles: usize,
    steps: u64,
    wall: f64,
    simulated: f64,
    neighbours: f64,
    /// The wall time `check` estimates for the same particle-steps, from the rate it
    /// measures on its still calibration tank of the same scheme and space.
    estimated: f64,
}

/// Runs the default case's job at `draft / resolution` in `dimensions` for `duration`
/// simulated seconds (the body forced from t = 0 as the job forces it).
fn time_one(
    resolution: usize,
    dimensions: Dimensions,
    duration: f64,
    settings: &[crate::case::Setting],
) -> Result<Timed> {
    let mut case = crate::builtin::parse(crate::builtin::DEFAULT_CASE, "default.toml")?
        .with_settings(settings)?;
    let draft = case.hull()?.draft;
    let fluid = case
        .fluid
        .as_mut()
        .context("the default case has [fluid]")?;
    fluid.dx = draft / resolution as f64;
    fluid.dimensions = Some(dimensions);
    let rc = coupling::radiation_case::from_case(&case)?;
    let job = rc
        .jobs()
        .into_iter()
        .next()
        .context("the default case has a job")?;
    let run = rc.run_for(&job)?;
    let rate = fluid_sph::cost::MeasuredRate::measure(
        &rc.scheme,
        run.layout.space(),
        crate::commands::radiation::CALIBRATION_TIME,
    )?;
    let setup = run.setup(&rc.scheme, &rc.modes, rc.kinematics)?;
    let particles = setup.particles.len();
    let mut sim = Simulation::new(setup)?;
    let mut driver = run.motion;
    // one untimed step builds the buffers
    sim.step(&mut driver)?;
    let (t0, s0) = (sim.time(), sim.steps());
    let start = Instant::now();
    while sim.time() < t0 + duration {
        sim.step(&mut driver)?;
    }
    let wall = start.elapsed().as_secs_f64();
    let steps = sim.steps() - s0;
    Ok(Timed {
        particles,
        steps,
        wall,
        estimated: particles as f64 * steps as f64 / rate.particle_steps_per_second,
        simulated: sim.time() - t0,
        neighbours: sim.neighbour_statistics().0,
    })
}

/// Times the default case in native 2-D and as a one-layer slab at each resolution
/// (particles across the draft) for `duration` simulated seconds, and prints the
/// figures and the slab-over-2-D ratio of wall seconds per simulated second.
pub fn section(
    resolutions: &[usize],
    duration: f64,
    settings: &[crate::case::Setting],
) -> Result<()> {
    if !(duration.is_finite() && duration > 0.0) {
        anyhow::bail!("--duration must be a positive number of simulated seconds (got {duration})");
    }
    if let Some(r) = resolutions.iter().find(|&&r| r < 2) {
        anyhow::bail!("--resolution {r}: give at least 2 particles across the draft");
    }
    println!(
        "case: the default heaving rectangle B/T = 2 at ω' = 0.8, {duration} s simulated per run, {} threads, simd {}",
        rayon::current_num_threads(),
        fluid_sph::cpu::pairs::simd_level()
    );
    println!(
        "{:>6} {:>8} {:>10} {:>8} {:>10} {:>12} {:>14} {:>16}",
        "dx",
        "space",
        "particles",
        "steps",
        "wall (s)",
        "neighbours",
        "wall s / sim s",
        "check's estimate"
    );
    for &res in resolutions {
        let mut per_second = Vec::new();
        for (name, dims) in [("2-D", Dimensions::Two), ("slab", Dimensions::Three)] {
            let t = time_one(res, dims, duration, settings)?;
            let rate = t.wall / t.simulated;
            println!(
                "{:>6} {name:>8} {:>10} {:>8} {:>10.2} {:>12.1} {rate:>14.2} {:>14.2} s",
                format!("T/{res}"),
                t.particles,
                t.steps,
                t.wall,
                t.neighbours,
                t.estimated
            );
            per_second.push(rate);
        }
        println!(
            "T/{res}: the slab takes {:.2} times as long as native 2-D per simulated second",
            per_second[1] / per_second[0]
        );
    }
    Ok(())
}
