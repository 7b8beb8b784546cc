//! A linear standing wave against linear theory (a small version of
//! `hydroelastic validate standing-wave`): the period from the dispersion relation, the
//! scheme's own damping bounded, and a laminar viscosity adding part of Lamb's decay
//! rate 2νk².

use fluid_sph::SchemeSpec;
use fluid_sph::standing_wave::{StandingWave, WaveDecay};

fn run(wave: &StandingWave, nu: f64) -> WaveDecay {
    let mut scheme = SchemeSpec::with_dx(wave.dx);
    scheme.laminar_viscosity = nu;
    wave.run(scheme, 6.0, |_, _| {}).unwrap()
}

#[test]
fn standing_wave_period_and_damping_follow_linear_theory() {
    let wave = StandingWave::new(0.25, 9.817, 0.05);
    let nu = 0.1;
    let (inviscid, viscous) = std::thread::scope(|s| {
        let a = s.spawn(|| run(&wave, 0.0));
        let b = s.spawn(|| run(&wave, nu));
        (a.join().unwrap(), b.join().unwrap())
    });
    let theory = wave.period(9.81);
    let period_err = (inviscid.period - theory) / theory;
    let added = viscous.rate - inviscid.rate;
    let lamb = wave.viscous_rate(nu);
    eprintln!(
        "λ = 9.817 m, dx = {:.4} m: period {:.4} s vs linear theory {theory:.4} s ({period_err:+.2e}); \
         decay {:.4}/s without ν, {:.4}/s with ν = {nu}: added {added:.4}/s vs Lamb's 2νk² = {lamb:.4}/s",
        wave.dx, inviscid.period, inviscid.rate, viscous.rate
    );
    // measured: 4.9 % short at λ/dx = 39 in native 2-D at this h = 1.3 dx (3.6 % on the
    // slab; at h = 2 dx the 2-D period is within 0.8 %: docs/notes/2026-12-25-native-2d.md)
    assert!(
        period_err.abs() < 0.05,
        "period {} vs {theory}",
        inviscid.period
    );
    // the scheme's own damping at this resolution (measured in native 2-D 0.030/s over
    // these 6 periods, on the slab 0.050/s): present, and not worse than this bound
    assert!(
        inviscid.rate > 0.0 && inviscid.rate < 0.08,
        "rate {}",
        inviscid.rate
    );
    // a laminar viscosity adds damping, but only part of Lamb's: the wave's strain sits
    // within 1/(2k) = 0.8 m of the surface, where the viscous term's kernel is cut
    // (measured in native 2-D: 36 % of 2νk² over 6 periods; on the slab 25 %)
    assert!(
        added > 0.1 * lamb && added < 1.1 * lamb,
        "added decay {added} vs 2νk² = {lamb}"
    );
}
