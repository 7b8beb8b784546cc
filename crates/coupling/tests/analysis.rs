//! The coefficient extraction against synthetic force histories, and the table formats.
#![allow(clippy::needless_range_loop)]

use coupling::fourier::{estimate, harmonic_amplitude, whole_periods, window_values};
use coupling::radiation::subtract_rest;
use coupling::table::{read_csv, write_csv};
use coupling::wamit;
use coupling::{Coefficient, ForceHistory, ForcedMotion, Job, RadiationRun, TankDesign};

/// Unevenly spaced sample times over `periods` periods, about `per_period` a period,
/// as a variable time step gives.
fn uneven_times(period: f64, periods: f64, per_period: f64, seed: u64) -> Vec<f64> {
    let mut t = vec![0.0];
    let mut s = seed;
    while *t.last().unwrap() < periods * period {
        let dt = period / per_period * (1.0 + 0.3 * rand(&mut s));
        t.push(t.last().unwrap() + dt);
    }
    t
}

fn rand(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

/// F(t) = A ω² q_a sin ωt − B ω q_a cos ωt + C q_a sin ωt + const + noise: once the
/// restoring C q and the constant are removed, A and B come back to 1e-6.
#[test]
fn recovers_added_mass_and_damping_from_a_synthetic_force() {
    let (a, b, c, f0) = (3.7e6, 1.9e6, 1.69e7, 9.4e7);
    let (omega, qa) = (1.3, 0.2);
    let motion = ForcedMotion {
        amplitude: qa,
        omega,
        ramp: 0.0,
        start: 0.0,
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    let t = uneven_times(period, 30.0, 2000.0, 7);
    let mut s = 7u64;
    let amplitude = a * omega * omega * qa;
    let mut history = ForceHistory::default();
    let mut f = Vec::new();
    for &ti in &t {
        let (q, _) = motion.at(ti);
        let noise = 3e-5 * amplitude * rand(&mut s);
        // radiation force + buoyancy + restoring (−C q) + noise
        f.push(
            a * omega * omega * qa * (omega * ti).sin() - b * omega * qa * (omega * ti).cos() + f0
                - c * q
                + noise,
        );
        history.t.push(ti);
        history.q.push(q);
    }
    // force at t = 0 is the buoyancy there
    f[0] = f0;
    history.forces = vec![f];
    let run = synthetic_run(omega, qa, c);
    let dynamic = run.dynamic_forces(&history);
    // every fit below uses the same steady window, after the ramp
    let fit = |f: &[f64]| estimate(&history.t, f, omega, qa, 2.0 * period, 28.0 * period).unwrap();
    let e = fit(&dynamic[0]);
    assert!(
        (e.added_mass - a).abs() < 1e-6 * a,
        "A = {} vs {a}",
        e.added_mass
    );
    assert!((e.damping - b).abs() < 1e-6 * b, "B = {} vs {b}", e.damping);
    assert!(e.windows > 90, "{} windows", e.windows);
    // without removing the restoring force A would be off by C/ω²
    let raw = fit(&history.forces[0]);
    assert!(((raw.added_mass - a) - (-c / (omega * omega))).abs() < 1e-5 * a);
    // a drifting static force (settling) leaves A and B unchanged: each window removes
    // its trend
    let drift = 0.02 * amplitude / period;
    let drifting: Vec<f64> = dynamic[0]
        .iter()
        .zip(&history.t)
        .map(|(f, ti)| f + drift * ti)
        .collect();
    let d = fit(&drifting);
    assert!(
        (d.added_mass - a).abs() < 1e-6 * a,
        "A = {} with drift",
        d.added_mass
    );
    assert!(
        (d.damping - b).abs() < 1e-6 * b,
        "B = {} with drift",
        d.damping
    );
    // the first harmonic of a pure sine
    let y: Vec<f64> = t
        .iter()
        .map(|&ti| 0.37 * (omega * ti + 0.4).sin())
        .collect();
    let amp = harmonic_amplitude(&t, &y, omega, 3.0, 3.0 + 10.0 * period).unwrap();
    assert!((amp - 0.37).abs() < 1e-6);
}

/// A force with a second harmonic as large as the first (the heave force of pitch
/// motion is quadratic in the motion) and a drift: every one-period window gives A and
/// B to 1e-6. The trend that each window fits is not orthogonal to sin 2ωt and cos 2ωt
/// over one period, so a fit without the second harmonic leaks it into A and B by
/// 0.59 of its amplitude, at a phase that turns from window to window.
#[test]
fn a_second_harmonic_does_not_leak_into_the_windows() {
    let (a, b) = (2.9e6, 1.1e6);
    let (omega, qa) = (1.2, 0.2);
    let period = 2.0 * std::f64::consts::PI / omega;
    let t = uneven_times(period, 12.0, 2000.0, 11);
    let first = a * omega * omega * qa;
    let drift = 0.05 * first / period;
    let f: Vec<f64> = t
        .iter()
        .map(|&ti| {
            first * (omega * ti).sin() - b * omega * qa * (omega * ti).cos()
                + 0.8 * first * (2.0 * omega * ti + 0.7).sin()
                + drift * ti
                + 4.1e7
        })
        .collect();
    let e = estimate(&t, &f, omega, qa, 1.0 * period, 11.0 * period).unwrap();
    assert!(e.windows >= 30, "{} windows", e.windows);
    assert!((e.added_mass - a).abs() < 1e-6 * a, "A = {}", e.added_mass);
    assert!((e.damping - b).abs() < 1e-6 * b, "B = {}", e.damping);
    assert!(
        e.added_mass_spread < 1e-6 * a && e.damping_spread < 1e-6 * b,
        "window spreads {} and {}",
        e.added_mass_spread,
        e.damping_spread
    );
}

/// A tank whose hull force rings after its hydrostatic start (a slow oscillation of a
/// few per cent of the buoyancy, as the submerged circle's, which each window's trend
/// fit mostly removes, and a decaying tank mode near the forcing frequency, which it
/// does not) spoils A and B fitted over a few periods; subtracting the same tank's
/// body-at-rest run, sampled at other (variable) times, recovers them.
#[test]
fn subtracting_the_rest_run_removes_the_tanks_own_slow_oscillation() {
    let (a, b, c, f0) = (2.7e3, 7.7e2, 0.0, 3.1e4);
    let (omega, qa) = (2.5057, 0.1);
    let motion = ForcedMotion {
        amplitude: qa,
        omega,
        ramp: 0.0,
        start: 0.0,
    };
    let period = 2.0 * std::f64::consts::PI / omega;
    let slow = |t: f64| {
        1.3e3 * (0.25 * omega * t + 0.7).sin() * (-t / 40.0).exp()
            + 3.0e2 * (0.85 * omega * t + 0.3).cos() * (-t / 30.0).exp()
    };
    let times = |seed: u64| uneven_times(period, 9.0, 3000.0, seed);
    let mut forced = ForceHistory::default();
    let mut f = Vec::new();
    for ti in times(11) {
        let (q, _) = motion.at(ti);
        f.push(
            a * omega * omega * qa * (omega * ti).sin() - b * omega * qa * (omega * ti).cos()
                + f0
                + slow(ti)
                - c * q,
        );
        forced.t.push(ti);
        forced.q.push(q);
    }
    forced.forces = vec![f];
    let rest_t = times(23);
    let rest = ForceHistory {
        q: vec![0.0; rest_t.len()],
        forces: vec![rest_t.iter().map(|&t| f0 + slow(t)).collect()],
        t: rest_t,
    };
    let run = synthetic_run(omega, qa, c);
    let fit = |h: &ForceHistory| {
        let dynamic = run.dynamic_forces(h);
        estimate(&h.t, &dynamic[0], omega, qa, 3.0 * period, 7.0 * period).unwrap()
    };
    let raw = fit(&forced);
    assert!(
        (raw.damping - b).abs() > 0.1 * b,
        "the tank's ringing should spoil B over 4 periods: {}",
        raw.damping
    );
    let clean = fit(&subtract_rest(&forced, &rest).unwrap());
    assert!(
        (clean.added_mass - a).abs() < 1e-4 * a && (clean.damping - b).abs() < 1e-3 * b,
        "A = {}, B = {} against {a}, {b}",
        clean.added_mass,
        clean.damping
    );
    // a rest run that stops early is refused
    let mut short = rest.clone();
    let keep = short.t.len() / 2;
    short.t.truncate(keep);
    short.forces[0].truncate(keep);
    let e = subtract_rest(&forced, &short).unwrap_err().to_string();
    assert!(e.contains("rest run covers"), "{e}");
}

/// A job that accepts a short tank is analysed to the end of its run, past the return
/// of the reflected waves, and its coefficients say so; the same job without it stops
/// its window at the reflections' return.
#[test]
fn a_short_tank_job_is_analysed_to_the_end_and_marked() {
    let (a, b, c) = (3.7e6, 1.9e6, 1.69e7);
    let (omega, qa) = (1.3, 0.2);
    let period = 2.0 * std::f64::consts::PI / omega;
    let reflections = synthetic_run(omega, qa, c).reflection_time;
    let duration = reflections + 6.0 * period;
    let long = |accept: bool| {
        synthetic_run_with(omega, qa, c, |j| {
            j.duration = Some(duration);
            j.accept_short_tank = accept;
        })
    };
    let (kept, accepted) = (long(false), long(true));
    assert_eq!(kept.steady.1, reflections);
    assert_eq!(accepted.steady.1, duration);
    let t = uneven_times(period, duration / period, 400.0, 5);
    let history = ForceHistory {
        q: t.iter().map(|&ti| qa * (omega * ti).sin()).collect(),
        forces: vec![
            t.iter()
                .map(|&ti| {
                    a * omega * omega * qa * (omega * ti).sin()
                        - b * omega * qa * (omega * ti).cos()
                        - c * qa * (omega * ti).sin()
                })
                .collect(),
        ],
        t,
    };
    let (before, _) = kept.analyse(&history).unwrap();
    let (past, _) = accepted.analyse(&history).unwrap();
    assert!(!before.past_reflections && !before.coefficients[0].past_reflections);
    assert!(past.past_reflections && past.coefficients.iter().all(|r| r.past_reflections));
    assert!(past.window.1 > reflections && before.window.1 <= reflections);
    assert!(past.windows > before.windows, "{} windows", past.windows);
    assert!((past.coefficients[0].added_mass - a).abs() < 1e-4 * a);
    // the mark survives coefficients.csv
    let dir = std::env::temp_dir().join(format!("coupling-short-tank-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("coefficients.csv");
    let rows = [before.coefficients, past.coefficients].concat();
    write_csv(&path, &rows).unwrap();
    let back = read_csv(&path).unwrap();
    assert_eq!(
        back.iter().map(|r| r.past_reflections).collect::<Vec<_>>(),
        [false, true]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// With no duration or periods given, a run ends when the reflected waves are back,
/// where its steady window ends: a job whose ramp leaves less than four periods before
/// then no longer runs on to four periods of motion the analysis would not use. A job
/// that accepts a short tank still runs them, since its window goes on past the
/// reflections.
#[test]
fn a_run_ends_at_the_reflections_return_unless_its_analysis_goes_past_it() {
    let (omega, c) = (1.3, 1.69e7);
    let period = 2.0 * std::f64::consts::PI / omega;
    let reflections = synthetic_run(omega, 0.2, c).reflection_time;
    // a ramp that leaves two periods of steady window before the reflections
    let ramp = reflections / period - 3.0;
    let late = |accept: bool| {
        synthetic_run_with(omega, 0.2, c, |j| {
            j.ramp_periods = ramp;
            j.accept_short_tank = accept;
        })
    };
    let (kept, accepted) = (late(false), late(true));
    let start = (ramp + 1.0) * period;
    assert!((kept.steady.0 - start).abs() < 1e-9 && (accepted.steady.0 - start).abs() < 1e-9);
    assert_eq!(kept.duration, reflections);
    assert_eq!(kept.steady.1, reflections);
    assert!((accepted.duration - (start + 4.0 * period)).abs() < 1e-9);
    assert_eq!(accepted.steady.1, accepted.duration);
    // where the reflections come after four periods, both run until they are back
    let early = synthetic_run(omega, 0.2, c);
    assert!(early.steady.0 + 4.0 * period < reflections);
    assert_eq!(early.duration, reflections);
}

fn synthetic_run(omega: f64, qa: f64, c: f64) -> RadiationRun {
    synthetic_run_with(omega, qa, c, |_| {})
}

fn synthetic_run_with(omega: f64, qa: f64, c: f64, edit: impl FnOnce(&mut Job)) -> RadiationRun {
    let hull = coupling::BoxHull {
        length: 120.0,
        breadth: 14.0,
        depth: 11.15,
        draft: 5.575,
        section: Default::default(),
        bilge_radius: 0.0,
    };
    let design = TankDesign::with_depth(30.0);
    let mut job = Job {
        mode: "heave".into(),
        omega,
        amplitude: qa,
        duration: None,
        periods: None,
        ramp_periods: 0.0,
        transient_periods: 1.0,
        settle_periods: 0.0,
        accept_short_tank: false,
        tank: design,
    };
    edit(&mut job);
    let modes = [modes::Mode::heave(120.0)];
    let mut scheme = fluid_sph::SchemeSpec::with_dx(1.0);
    scheme.density = 1025.0;
    let mut run = RadiationRun::new(&job, &hull, &modes, &scheme, None).unwrap();
    // the hull of the lattice: L = 120, B = 14 → C = ρ g B L
    assert!((run.restoring[0] - 1025.0 * 9.81 * 14.0 * 120.0).abs() < 1e-6 * run.restoring[0]);
    run.restoring[0] = c;
    run
}

fn sample_rows() -> Vec<Coefficient> {
    let mk = |r: &str, s: &str, w: f64, a: f64, b: f64| Coefficient {
        mode_r: r.into(),
        mode_s: s.into(),
        omega: w,
        added_mass: a,
        damping: b,
        added_mass_spread: 0.0,
        damping_spread: 0.0,
        past_reflections: false,
    };
    vec![
        mk("heave", "heave", 1.6, 9.1e6, 2.2e6),
        mk("heave", "2VB", 1.6, -1.2e5, 3.0e4),
        mk("pitch", "pitch", 1.6, 2.5e6, 6.0e5),
        mk("pitch", "3VB", 1.6, 4.0e5, -2.0e4),
        mk("2VB", "heave", 1.8, -1.1e5, 2.8e4),
    ]
}

#[test]
fn csv_and_wamit_tables_round_trip() {
    let dir = std::env::temp_dir().join(format!("coupling-tables-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rows = sample_rows();
    write_csv(&dir.join("c.csv"), &rows).unwrap();
    let header = std::fs::read_to_string(dir.join("c.csv")).unwrap();
    assert!(
        header
            .starts_with("mode_r,mode_s,omega,added_mass,damping,added_mass_spread,damping_spread")
    );
    assert_eq!(read_csv(&dir.join("c.csv")).unwrap(), rows);
    let names: Vec<String> = ["heave", "pitch", "2VB", "3VB"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let wm = wamit::wamit_modes(&names, 1.0 / 60.0);
    assert_eq!(
        wm.iter().map(|m| m.index).collect::<Vec<_>>(),
        vec![3, 5, 7, 8]
    );
    wamit::write(&dir.join("c.1"), &rows, &wm, 1025.0).unwrap();
    let text = std::fs::read_to_string(dir.join("c.1")).unwrap();
    // pitch per radian: A_55 = A_pp · 60²
    let line = text
        .lines()
        .find(|l| {
            l.split_whitespace().nth(1) == Some("5") && l.split_whitespace().nth(2) == Some("5")
        })
        .unwrap();
    let a55: f64 = line.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!((a55 - 2.5e6 * 3600.0 / 1025.0).abs() < 1e-5 * a55);
    let back = wamit::read(&dir.join("c.1"), &wm, 1025.0).unwrap();
    for r in &rows {
        let b = back
            .iter()
            .find(|b| {
                b.mode_r == r.mode_r && b.mode_s == r.mode_s && (b.omega - r.omega).abs() < 1e-5
            })
            .unwrap();
        assert!((b.added_mass - r.added_mass).abs() < 1e-5 * r.added_mass.abs());
        assert!((b.damping - r.damping).abs() < 1e-5 * r.damping.abs());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The window of a forced body's mean power (and of a first harmonic) is cut to whole
/// periods from its start.
#[test]
fn the_power_window_is_cut_to_whole_periods() {
    let t = 2.5076;
    // a window 4.75 periods long (the default case's analysis window)
    let (a, b) = whole_periods(7.5227, 19.4336, t).unwrap();
    assert_eq!(a, 7.5227);
    assert!((b - (7.5227 + 4.0 * t)).abs() < 1e-12, "{b}");
    // an exact multiple is kept whole, despite round-off
    let (_, b) = whole_periods(0.0, 3.0 * 0.1, 0.1).unwrap();
    assert!((b - 0.3).abs() < 1e-12, "{b}");
    assert!(whole_periods(1.0, 1.9, 1.0).is_none());
}

/// The windows that `estimate` averages, one by one: a damping that changes half-way
/// through shows in the windows wholly before and after the change (with the added mass), the windows are a
/// quarter period apart inside the interval, and their mean is the estimate.
#[test]
fn the_window_values_follow_a_damping_that_changes() {
    let (a, b1, b2) = (1.6e3, 4.0e2, 9.0e2);
    let (omega, qa) = (2.5057, 0.1);
    let period = 2.0 * std::f64::consts::PI / omega;
    let t = uneven_times(period, 12.0, 400.0, 7);
    let change = 6.1 * period;
    let f: Vec<f64> = t
        .iter()
        .map(|&ti| {
            let b = if ti < change { b1 } else { b2 };
            a * omega * omega * qa * (omega * ti).sin() - b * omega * qa * (omega * ti).cos()
        })
        .collect();
    let (t0, t1) = (1.0 * period, 11.0 * period);
    let windows = window_values(&t, &f, omega, qa, t0, t1).unwrap();
    let w = &windows.values;
    assert_eq!(w.len(), 37);
    for (k, v) in w.iter().enumerate() {
        assert!((v.centre - (t0 + 0.5 * period + 0.25 * period * k as f64)).abs() < 1e-12);
        let (lo, hi) = (v.centre - 0.5 * period, v.centre + 0.5 * period);
        if hi <= change || lo >= change {
            assert!(
                (v.added_mass - a).abs() < 1e-6 * a,
                "window {k}: A = {}",
                v.added_mass
            );
        }
        if hi <= change {
            assert!(
                (v.damping - b1).abs() < 1e-6 * b1,
                "window {k}: B = {}",
                v.damping
            );
        } else if lo >= change {
            assert!(
                (v.damping - b2).abs() < 1e-6 * b2,
                "window {k}: B = {}",
                v.damping
            );
        }
    }
    let e = estimate(&t, &f, omega, qa, t0, t1).unwrap();
    let mean = w.iter().map(|v| v.damping).sum::<f64>() / w.len() as f64;
    assert!((e.damping - mean).abs() < 1e-9 * mean);
    assert_eq!(e.windows, w.len());
    assert!((e.interval.0 - t0).abs() < 1e-12 && (e.interval.1 - t1).abs() < 1e-9);
    let (lo, hi) = w.iter().fold((f64::MAX, f64::MIN), |(l, h), v| {
        (l.min(v.damping), h.max(v.damping))
    });
    assert!((e.damping_spread - (hi - lo)).abs() < 1e-9 * hi);
    assert!(e.damping_spread >= (b2 - b1) * (1.0 - 1e-6));
}
