//! The GPU backend against the CPU one: the WGSL shader validates with naga, and on a
//! wgpu adapter (lavapipe in CI) the pair terms of the dam-break slab and the still
//! tank equal the CPU's within f32 tolerance, and whole runs agree.
//!
//! With `HYDROELASTIC_REQUIRE_GPU` set (as `.ci/run` does) a missing adapter fails
//! these tests; without it they say they were skipped.

use fluid_sph::cases::{DamBreak, HydrostaticTank, Layout};
use fluid_sph::gpu::{Backend, GpuContext};
use fluid_sph::{AtRest, SchemeSpec, Setup, Simulation};

fn adapter_present() -> bool {
    match GpuContext::new() {
        Ok(c) => {
            eprintln!("GPU adapter: {}", c.adapter);
            true
        }
        Err(e) => {
            if std::env::var_os("HYDROELASTIC_REQUIRE_GPU").is_some() {
                panic!("HYDROELASTIC_REQUIRE_GPU is set but there is no adapter: {e}");
            }
            eprintln!("skipped: no GPU adapter ({e})");
            false
        }
    }
}

#[test]
fn the_pair_shader_validates_with_naga() {
    let module = naga::front::wgsl::parse_str(fluid_sph::gpu::pairs::SHADER).expect("parses");
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .expect("validates");
}

fn with_backend(setup: &Setup, backend: Backend) -> Simulation {
    let mut s = setup.clone();
    s.scheme.backend = backend;
    Simulation::new(s).unwrap()
}

/// Largest |a − b| over the largest |a|, for vectors and scalars.
fn relative_difference(a: &[[f32; 3]], b: &[[f32; 3]], da: &[f32], db: &[f32]) -> (f64, f64) {
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs() as f64));
    let diff = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() as f64));
    let dscale = da.iter().fold(0.0f64, |m, v| m.max(v.abs() as f64));
    let ddiff = da
        .iter()
        .zip(db)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs() as f64));
    (diff / scale, ddiff / dscale)
}

fn rates_agree(setup: Setup, steps: usize, what: &str) {
    let mut cpu = with_backend(&setup, Backend::Cpu);
    let mut gpu = with_backend(&setup, Backend::Gpu);
    assert!(gpu.backend_name().starts_with("gpu"));
    let mut drv = AtRest(0);
    for _ in 0..steps {
        cpu.step(&mut drv).unwrap();
    }
    gpu.restore(cpu.particles().clone(), cpu.time(), cpu.steps())
        .unwrap();
    let (ac, dc) = cpu.evaluate_rates().unwrap();
    let (ag, dg) = gpu.evaluate_rates().unwrap();
    let (ea, ed) = relative_difference(&ac, &ag, &dc, &dg);
    eprintln!("{what}: max acceleration difference {ea:.2e}, dρ/dt {ed:.2e} (relative)");
    assert!(ea < 1e-4 && ed < 1e-4, "{what}: {ea:e}, {ed:e}");
}

#[test]
fn gpu_pair_terms_equal_the_cpu_ones() {
    if !adapter_present() {
        return;
    }
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    rates_agree(db.setup(db.scheme()), 200, "dam-break slab");
    // with the laminar viscosity large enough to matter (ν ∇²u ~ g)
    let mut viscous = db.scheme();
    viscous.laminar_viscosity = 1e-3;
    rates_agree(db.setup(viscous), 200, "viscous dam-break slab");
    // Antuono's diffusion: the host's renormalised density gradients travel to the GPU
    let mut antuono = db.scheme();
    antuono.density_diffusion = fluid_sph::DensityDiffusion::Antuono;
    rates_agree(db.setup(antuono), 200, "dam-break slab, Antuono diffusion");
    let tank = HydrostaticTank::adami(0.1);
    rates_agree(tank.setup(tank.scheme()), 50, "still tank");
}

#[test]
fn a_gpu_run_follows_the_cpu_run() {
    if !adapter_present() {
        return;
    }
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    let scheme: SchemeSpec = db.scheme();
    let dx = scheme.dx;
    let setup = db.setup(scheme);
    let mut cpu = with_backend(&setup, Backend::Cpu);
    let mut gpu = with_backend(&setup, Backend::Gpu);
    let mut drv = AtRest(0);
    for _ in 0..150 {
        cpu.step(&mut drv).unwrap();
        gpu.step(&mut drv).unwrap();
    }
    let order_c = cpu.particles().id_order();
    let order_g = gpu.particles().id_order();
    let (pc, pg) = (&cpu.particles().pos, &gpu.particles().pos);
    let mut worst = 0.0f64;
    for (&i, &j) in order_c.iter().zip(&order_g) {
        let d = (0..3)
            .map(|a| (pc[i as usize][a] - pg[j as usize][a]).powi(2))
            .sum::<f64>()
            .sqrt();
        worst = worst.max(d);
    }
    eprintln!(
        "after 150 steps (t = {:.4} s): largest position difference {:.2e} dx",
        cpu.time(),
        worst / dx
    );
    assert!((cpu.time() - gpu.time()).abs() < 1e-6 * cpu.time());
    assert!(worst < 1e-3 * dx, "{:e} dx", worst / dx);
    // Where the adapter records timestamps (lavapipe does), the kernel time they give
    // is positive and lies within the dispatch's wall-clock time, which contains it.
    let t = gpu.gpu_timings().expect("the GPU stage ran");
    assert_eq!(t.evaluations, 300, "two evaluations a step");
    match t.kernel {
        Some(k) => {
            eprintln!(
                "pair kernel {:.3} ms per evaluation (timestamps), dispatch + read-back {:.3} ms",
                1e3 * k / 300.0,
                1e3 * t.compute / 300.0
            );
            assert!(
                k > 0.0 && k <= t.compute,
                "kernel {k} s, dispatch {} s",
                t.compute
            );
        }
        None => eprintln!("the adapter records no timestamps"),
    }
}

#[test]
fn auto_gives_a_backend_and_cpu_never_asks_for_an_adapter() {
    let db = DamBreak::koshizuka_oka(10, Layout::Slab { layers: 1 });
    let setup = db.setup(db.scheme());
    let cpu = with_backend(&setup, Backend::Cpu);
    assert!(cpu.backend_name().starts_with("cpu"));
    let auto = with_backend(&setup, Backend::Auto);
    let present = GpuContext::adapter_present();
    assert_eq!(auto.backend_name().starts_with("gpu"), present);
}
