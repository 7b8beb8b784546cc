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

/// Precision on the paper's domain size: the dam-break slab moved 490 m along x, with
/// a wall particle left at the origin so the neighbour grid spans the whole 500 m,
/// gives on the GPU the rates the CPU gives for it at the origin, to f32
/// round-off of a cell (both work on f32 offsets from each particle's cell corner).
#[test]
fn the_gpu_keeps_its_accuracy_500_m_from_the_origin() {
    if !adapter_present() {
        return;
    }
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    let near = db.setup(db.scheme());
    let mut far = near.clone();
    for p in far.particles.pos.iter_mut() {
        p[0] += 490.0;
    }
    far.particles
        .push([0.0, 0.0, 0.0], 1000.0, 1.0, fluid_sph::Kind::Wall);
    let n = near.particles.len();
    let (ac, dc) = with_backend(&near, Backend::Cpu).evaluate_rates().unwrap();
    let (ag, dg) = with_backend(&far, Backend::Gpu).evaluate_rates().unwrap();
    let (ea, ed) = relative_difference(&ac, &ag[..n], &dc, &dg[..n]);
    eprintln!(
        "GPU at 490 m against the CPU at the origin: acceleration {ea:.2e}, dρ/dt {ed:.2e} (relative)"
    );
    assert!(ea < 1e-4 && ed < 1e-4, "{ea:e}, {ed:e}");
}

/// A grid too large for the adapter's bindings is refused with the numbers, not a
/// panic inside wgpu: the L/20 dam-break slab (7.3 mm spacing) stretched over
/// 500 m × 100 m by two far wall particles needs about 10⁹ bytes of cell-key starts,
/// more than the 128 MiB lavapipe binds (on an adapter that binds that much the run
/// goes on and the test says so).
#[test]
fn a_grid_beyond_the_adapter_s_limits_is_refused_with_the_numbers() {
    if !adapter_present() {
        return;
    }
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    let mut wide = db.setup(db.scheme());
    for p in [[-250.0, 0.0, -50.0], [250.0, 0.0, 50.0]] {
        wide.particles.push(p, 1000.0, 1.0, fluid_sph::Kind::Wall);
    }
    wide.scheme.backend = Backend::Gpu;
    match Simulation::new(wide) {
        Err(e) => {
            let msg = e.to_string();
            eprintln!("refused: {msg}");
            assert!(msg.contains("cell keys") && msg.contains("bytes"), "{msg}");
        }
        Ok(_) => eprintln!("this adapter binds the whole grid"),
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
