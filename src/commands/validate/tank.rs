//! The still-water tank (Adami et al. 2012) and the dam break (Martin & Moyce 1952; Koshizuka & Oka 1996).

use super::*;

/// Adami et al. (2012) hydrostatic tank at spacing `dx`, for `duration` seconds:
/// mid-depth pressure against ρ g d, free-surface drift and kinetic energy.
pub fn still_water(
    dx: f64,
    duration: f64,
    slab: bool,
    settings: &[crate::case::Setting],
    quiet: bool,
) -> Result<()> {
    let mut tank = HydrostaticTank::adami(dx);
    if slab {
        tank.layout = Layout::Slab { layers: 1 };
    }
    let scheme = crate::case::apply_to_scheme(&tank.scheme(), settings, "validate still-water")?;
    let diffusion = scheme.density_diffusion;
    let mut sim = Simulation::new(tank.setup(scheme)).map_err(anyhow::Error::from)?;
    let n = sim.particles().len();
    println!(
        "Adami et al. (2012) tank: 2 × 0.9, g = 1, dx = {dx}, {n} particles, {}, {diffusion:?} diffusion",
        layout_name(tank.layout)
    );
    let fluid_mass: f64 = (0..n)
        .filter(|&i| sim.particles().kind[i] == Kind::Fluid)
        .map(|i| sim.particles().mass[i])
        .sum();
    let scale = fluid_mass * tank.gravity * tank.depth;
    let y = 0.5 * dx;
    let mut progress = Progress::new(!quiet, "still water", 0.0, duration, n);
    let mut drv = AtRest(0);
    let mut next = 1.0;
    let start = Instant::now();
    println!(
        "{:>6} {:>12} {:>10} {:>12} {:>10}",
        "t (s)", "p_mid (Pa)", "p/ρgd − 1", "η − H (dx)", "KE/(MgH)"
    );
    while sim.time() < duration {
        sim.step(&mut drv).map_err(anyhow::Error::from)?;
        progress.update(sim.steps(), sim.time());
        if sim.time() >= next {
            next += 1.0;
            let c = &sim.constants;
            let snap = sim.snapshot();
            let p = snap
                .pressure_at(&c.kernel, [1.0, y, 0.45])
                .unwrap_or(f64::NAN);
            let eta = snap
                .surface_elevation(&c.kernel, 1.0, y, [0.5, 1.08])
                .unwrap_or(f64::NAN);
            let rgd = 1000.0 * sim.gravity_at(sim.time()) * 0.45;
            progress.finish();
            println!(
                "{:>6.1} {:>12.2} {:>+10.4} {:>+12.3} {:>10.2e}",
                sim.time(),
                p,
                p / rgd - 1.0,
                (eta - tank.depth) / dx,
                sim.particles().fluid_kinetic_energy() / scale
            );
            progress = Progress::new(!quiet, "still water", sim.time(), duration, n);
        }
    }
    progress.finish();
    println!(
        "{} steps in {:.1} s",
        sim.steps(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Koshizuka & Oka (1996) dam break at L/`resolution`, in native 2-D, as a slab or in
/// 3-D (a tank as wide as the column is long, halved by a symmetry plane), against
/// their data and Martin & Moyce's front speed.
pub fn dam_break(
    resolution: usize,
    layout: Layout,
    settings: &[crate::case::Setting],
    quiet: bool,
) -> Result<()> {
    let db = DamBreak::koshizuka_oka(resolution, layout);
    let scheme = crate::case::apply_to_scheme(&db.scheme(), settings, "validate dam-break")?;
    let g = scheme.gravity;
    let hc = scheme.h_coefficient;
    let mut sim = Simulation::new(db.setup(scheme)).map_err(anyhow::Error::from)?;
    let n = sim.particles().len();
    println!(
        "Koshizuka & Oka (1996) dam break, L = 0.146 m, dx = L/{resolution}, h = {hc} dx, {n} particles, {}",
        layout_name(layout)
    );
    let end_t = 2.6;
    let end = end_t / (2.0 * g / db.column).sqrt();
    let mut progress = Progress::new(!quiet, "dam break", 0.0, end, n);
    let mut drv = AtRest(0);
    let marks = [0.5, 1.0, 1.5, 2.0, 2.5];
    let mut k = 0;
    let mut rows = Vec::new();
    let start = Instant::now();
    while k < marks.len() {
        sim.step(&mut drv).map_err(anyhow::Error::from)?;
        progress.update(sim.steps(), sim.time());
        let t = db.nondimensional_time(sim.time(), g);
        while k < marks.len() && t >= marks[k] {
            rows.push((marks[k], db.front(sim.particles()) / db.column));
            k += 1;
        }
    }
    progress.finish();
    // the lags: how much later each experiment's front reaches the run's position
    // (a constant lag is a later start, the gate's removal, not a different speed)
    println!(
        "{:>5} {:>8} {:>9} {:>8} {:>11} {:>11}",
        "T", "Z/L", "K&O", "diff", "lag K&O", "lag M&M"
    );
    for (t, z) in &rows {
        let d = interpolate(&KOSHIZUKA_OKA, *t);
        // Martin & Moyce's table starts at Z/a = 1.217
        let mm_lag = if *z >= MARTIN_MOYCE[0].1 {
            format!("{:+.3}", front_time_lag(&MARTIN_MOYCE, *t, *z))
        } else {
            "–".to_string()
        };
        println!(
            "{t:>5.2} {z:>8.3} {d:>9.3} {:>+7.1}% {:>+11.3} {mm_lag:>11}",
            100.0 * (z - d) / d,
            front_time_lag(&KOSHIZUKA_OKA, *t, *z)
        );
    }
    let speed = (rows[4].1 - rows[3].1) / 0.5;
    let (a, b) = (MARTIN_MOYCE[2], MARTIN_MOYCE[3]);
    let mm = (b.1 - a.1) / (b.0 - a.0);
    println!(
        "front speed T 2.0–2.5: {speed:.3} L per T; Martin & Moyce (1952) {mm:.3} ({:+.1}%)",
        100.0 * (speed - mm) / mm
    );
    println!(
        "{} steps in {:.1} s",
        sim.steps(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
