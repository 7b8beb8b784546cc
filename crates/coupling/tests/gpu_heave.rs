//! A forced-heave radiation run on the GPU backend (the whole step resident there:
//! body placement and force projection included) gives the same generalised force
//! history as on the CPU (within 1 % of the dynamic force), on the coarse heaving
//! rectangle of the built-in default case (a periodic slab), with plain DBC, with
//! mDBC, and with mDBC, α = 0 and particle shifting. With `HYDROELASTIC_REQUIRE_GPU`
//! set (CI) a missing adapter is a failure; without it the test says it was skipped.

use coupling::{BoxHull, Job, RadiationRun, TankDesign};
use fluid_sph::gpu::{Backend, GpuContext};
use fluid_sph::{SchemeSpec, Simulation};

#[test]
fn forced_heave_forces_agree_between_backends() {
    if let Err(e) = GpuContext::new() {
        if std::env::var_os("HYDROELASTIC_REQUIRE_GPU").is_some() {
            panic!("HYDROELASTIC_REQUIRE_GPU is set but there is no adapter: {e}");
        }
        eprintln!("skipped: no GPU adapter ({e})");
        return;
    }
    let hull = BoxHull::box_section(2.0, 1.0, 2.0);
    // (mode, scheme, tank layers, simulated time): plain DBC at h = 1.3 dx with 2 layers,
    // and the radiation cases' mDBC at h = 2 dx with 4 (the ghost densities of walls and
    // hull on the GPU too), each over its first 0.6 s (about the quarter-period ramp)
    let mut mdbc = SchemeSpec::with_dx(0.25);
    mdbc.boundary = fluid_sph::BoundaryModel::Mdbc;
    mdbc.h_coefficient = 2.0;
    // and the shifting cases' α = 0 with particle shifting (and its Taylor correction)
    let mut shifting = mdbc.clone();
    shifting.alpha = 0.0;
    shifting.shifting = Some(2.0);
    shifting.shifting_correction = true;
    for (what, mut scheme, layers, duration) in [
        ("DBC", SchemeSpec::with_dx(0.25), 2, 0.6),
        ("mDBC", mdbc, 4, 0.6),
        ("mDBC, alpha = 0, shifting", shifting, 4, 0.6),
    ] {
        scheme.density = 1000.0;
        let (amplitude, worst) = compare(&hull, &scheme, layers, duration);
        assert!(
            amplitude > 100.0,
            "{what}: the body hardly moved: {amplitude}"
        );
        assert!(worst < 0.01 * amplitude, "{what}: {worst} vs {amplitude}");
    }
}

/// The heave force's dynamic amplitude over the CPU run and its largest CPU–GPU
/// difference (N/m).
fn compare(hull: &BoxHull, scheme: &SchemeSpec, layers: usize, duration: f64) -> (f64, f64) {
    let design = TankDesign {
        wave_zone_wavelengths: 1.0,
        damping_zone_wavelengths: 0.5,
        half: false,
        layers,
        ..TankDesign::with_depth(5.0)
    };
    let job = Job {
        mode: "heave".into(),
        omega: 2.5057,
        amplitude: 0.1,
        duration: Some(duration),
        periods: None,
        ramp_periods: 0.25,
        transient_periods: 0.0,
        settle_periods: 0.0,
        accept_short_tank: false,
        tank: design,
    };
    let modes = [modes::Mode::heave(1.0)];
    let run = RadiationRun::new(&job, hull, &modes, scheme, Some(1)).unwrap();
    let history = |backend: Backend| {
        let mut s = scheme.clone();
        s.backend = backend;
        let setup = run
            .setup(&s, &modes, modes::DisplacementModel::Vertical)
            .unwrap();
        let mut sim = Simulation::new(setup).unwrap();
        if backend == Backend::Gpu {
            // the periodic slab, the damping zones and the moving body: all on the GPU
            assert!(
                sim.backend_name().contains("whole step"),
                "{}",
                sim.backend_name()
            );
        }
        let mut drv = run.motion;
        let mut f = Vec::new();
        while sim.time() < run.duration {
            let info = sim.step(&mut drv).unwrap();
            f.push((info.time, run.whole_body(&info.body_forces)[0]));
        }
        f
    };
    let cpu = history(Backend::Cpu);
    let gpu = history(Backend::Gpu);
    assert_eq!(cpu.len(), gpu.len(), "the time steps differ");
    let f0 = cpu[0].1;
    let amplitude = cpu.iter().fold(0.0f64, |m, (_, f)| m.max((f - f0).abs()));
    let worst = cpu
        .iter()
        .zip(&gpu)
        .fold(0.0f64, |m, (a, b)| m.max((a.1 - b.1).abs()));
    eprintln!(
        "{} ({} steps): dynamic force amplitude {amplitude:.1} N/m, largest CPU–GPU difference {worst:.3e} N/m",
        match (scheme.boundary, scheme.shifting) {
            (_, Some(_)) => "mDBC, alpha = 0, shifting",
            (fluid_sph::BoundaryModel::Mdbc, None) => "mDBC",
            _ => "DBC",
        },
        cpu.len()
    );
    (amplitude, worst)
}
