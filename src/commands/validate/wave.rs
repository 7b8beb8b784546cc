//! The linear standing wave: its period against the dispersion relation and its decay against a viscous fluid's.

use super::*;

/// The wave `validate standing-wave` runs: its spacing, wavelength, amplitude, length
/// of run, and the space (native 2-D, or the quasi-2-D slab).
#[derive(Debug, Clone, Copy)]
pub struct WaveRun {
    /// Particle spacing asked for (m); the one used fills the wavelength.
    pub dx: f64,
    /// Wavelength (m).
    pub wavelength: f64,
    /// Surface amplitude (m).
    pub amplitude: f64,
    /// Periods after the start.
    pub periods: f64,
    /// A quasi-2-D periodic slab instead of native 2-D.
    pub slab: bool,
}

/// A linear standing wave (λ = `wavelength`, amplitude `amplitude`, half a wavelength
/// deep) at spacing `dx` for `periods` periods, on the solver's default scheme changed
/// by `settings` (`--set fluid.*`): its period against the dispersion relation and its
/// decay as an equivalent viscosity; with a laminar viscosity ν > 0 a second run
/// without it gives the decay the term adds, against Lamb's 2νk².
pub fn standing_wave(
    choice: WaveRun,
    viscosity: f64,
    settings: &[crate::case::Setting],
    quiet: bool,
) -> Result<()> {
    let WaveRun {
        dx,
        wavelength,
        amplitude,
        periods,
        slab,
    } = choice;
    let mut wave = StandingWave::new(dx, wavelength, amplitude);
    if slab {
        wave.dimensions = fluid_sph::Dimensions::Three;
    }
    let base_scheme = crate::case::apply_to_scheme(
        &fluid_sph::SchemeSpec::with_dx(wave.dx),
        settings,
        "validate standing-wave",
    )?;
    let diffusion = base_scheme.density_diffusion;
    let g = base_scheme.gravity;
    let k = wave.wavenumber();
    let run = |nu: f64| -> Result<WaveDecay> {
        let mut scheme = base_scheme.clone();
        scheme.laminar_viscosity = nu;
        let n = wave.setup(scheme.clone()).particles.len();
        let end = wave.settle + periods * wave.period(g);
        let label = format!("standing wave ν = {nu}");
        let mut progress = Progress::new(!quiet, &label, 0.0, end, n);
        let decay = wave
            .run(scheme, periods, |sim, t| {
                progress.update(sim.steps(), t.min(end))
            })
            .map_err(anyhow::Error::from)?;
        progress.finish();
        Ok(decay)
    };
    println!(
        "standing wave ({}): λ = {wavelength} m, a = {amplitude} m, depth {} m, dx = {:.5} m (λ/dx = {:.0}, the spacing nearest --dx {dx} that fills λ), {diffusion:?} diffusion (δ = {}), α = {}, h = {} dx, shifting {:?}, {periods} periods after {:.2} s at rest",
        if slab {
            "quasi-2-D periodic slab"
        } else {
            "native 2-D"
        },
        wave.depth(),
        wave.dx,
        wavelength / wave.dx,
        base_scheme.delta,
        base_scheme.alpha,
        base_scheme.h_coefficient,
        base_scheme.shifting,
        wave.settle
    );
    let base = run(0.0)?;
    println!("{:>8} {:>12}", "t (s)", "|a| (m)");
    for (t, a) in &base.peaks {
        println!("{t:>8.2} {a:>12.5}");
    }
    let theory = wave.period(g);
    println!(
        "period {:.4} s, linear theory (ω² = g k tanh kd) {theory:.4} s: {:+.2} %",
        base.period,
        100.0 * (base.period / theory - 1.0)
    );
    println!(
        "amplitude decay {:.4} ± {:.4}/s, {:.2} ± {:.2} % of the amplitude a period: the scheme damps like a fluid of ν = {:.4} m²/s (2νk² = rate)",
        base.rate,
        base.rate_error,
        100.0 * (1.0 - (-base.rate * theory).exp()),
        100.0 * base.rate_error * theory,
        base.rate / (2.0 * k * k)
    );
    if viscosity > 0.0 {
        let viscous = run(viscosity)?;
        let added = viscous.rate - base.rate;
        let lamb = wave.viscous_rate(viscosity);
        println!(
            "with ν = {viscosity} m²/s: decay {:.4}/s, added {added:.4}/s against Lamb's 2νk² = {lamb:.4}/s ({:+.1} %)",
            viscous.rate,
            100.0 * (added / lamb - 1.0)
        );
    }
    Ok(())
}
