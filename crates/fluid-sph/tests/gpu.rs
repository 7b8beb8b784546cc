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
fn the_shaders_validate_with_naga() {
    for (name, source) in [
        ("pairs.wgsl", fluid_sph::gpu::pairs::SHADER),
        ("sort.wgsl", fluid_sph::gpu::sort::SHADER),
        ("integrate.wgsl", fluid_sph::gpu::integrate::SHADER),
        ("shifting.wgsl", fluid_sph::gpu::shifting::SHADER),
    ] {
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("{name} does not parse: {e}"));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name} does not validate: {e:?}"));
    }
}

fn with_backend(setup: &Setup, backend: Backend) -> Simulation {
    let mut s = setup.clone();
    s.scheme.backend = backend;
    Simulation::new(s).unwrap()
}

/// The GPU evaluating only the pair terms over the host's view.
fn pair_stage(setup: &Setup) -> Simulation {
    let mut s = setup.clone();
    s.scheme.gpu_whole_step = false;
    let sim = with_backend(&s, Backend::Gpu);
    assert!(sim.backend_name().contains("pair terms only"));
    sim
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
    let mut gpu = pair_stage(&setup);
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
    rates_agree(db.setup(viscous.clone()), 200, "viscous dam-break slab");
    // both viscous terms scaled in the fluid–wall pairs
    viscous.boundary_viscosity = 0.3;
    rates_agree(
        db.setup(viscous),
        200,
        "viscous dam-break slab, wall factor 0.3",
    );
    // density diffusion over the fluid's wall neighbours as well
    let mut walls = db.scheme();
    walls.diffuse_with_boundary = true;
    rates_agree(
        db.setup(walls),
        200,
        "dam-break slab, diffusion over the walls too",
    );
    // Antuono's diffusion: the host's renormalised density gradients travel to the GPU
    let mut antuono = db.scheme();
    antuono.density_diffusion = fluid_sph::DensityDiffusion::Antuono;
    rates_agree(db.setup(antuono), 200, "dam-break slab, Antuono diffusion");
    let tank = HydrostaticTank::adami(0.1);
    rates_agree(tank.setup(tank.scheme()), 50, "still tank in native 2-D");
    // Antuono's diffusion across a symmetry plane: a density that rises towards the
    // plane has gradients of opposite x sign in the fluid and in its mirror image, so
    // the mirrored rows must flip the gradient as they flip the velocity
    let mut antuono = tank.scheme();
    antuono.density_diffusion = fluid_sph::DensityDiffusion::Antuono;
    let mut half = tank.setup(antuono);
    let mid = 0.5 * tank.width;
    halve_at(&mut half, mid);
    for i in 0..half.particles.len() {
        if half.particles.kind[i].is_fluid() {
            half.particles.rho[i] += 2.0 * (1.0 - (half.particles.pos[i][0] - mid) / mid);
        }
    }
    rates_agree(
        half,
        0,
        "still tank in native 2-D, Antuono diffusion, half with a mirror at x = const",
    );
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
    let mut gpu = pair_stage(&setup);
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

/// The L/20 dam-break slab at the origin, and moved 1490 m along x with a wall particle
/// left at the origin so that the neighbour grid spans the whole 1.5 km (three times
/// the paper's tank, and 8.6 million cell keys: the per-key kernels of the resident
/// sort then need a two-dimensional dispatch, more than 65,535 workgroups of 64).
fn slab_near_and_far() -> (DamBreak, Setup, Setup) {
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    let near = db.setup(db.scheme());
    let mut far = near.clone();
    for p in far.particles.pos.iter_mut() {
        p[0] += 1490.0;
    }
    far.particles
        .push([0.0, 0.0, 0.0], 1000.0, 1.0, fluid_sph::Kind::Wall);
    (db, near, far)
}

/// Precision beyond the paper's domain size: the dam-break slab moved 1490 m along x,
/// with a wall particle left at the origin so the neighbour grid spans the whole 1.5 km,
/// gives on the GPU the rates the CPU gives for it at the origin, to f32
/// round-off of a cell (both work on f32 offsets from each particle's cell corner).
#[test]
fn the_gpu_keeps_its_accuracy_1500_m_from_the_origin() {
    if !adapter_present() {
        return;
    }
    let (_, near, far) = slab_near_and_far();
    let n = near.particles.len();
    let (ac, dc) = with_backend(&near, Backend::Cpu).evaluate_rates().unwrap();
    let (ag, dg) = pair_stage(&far).evaluate_rates().unwrap();
    let (ea, ed) = relative_difference(&ac, &ag[..n], &dc, &dg[..n]);
    eprintln!(
        "GPU at 1490 m against the CPU at the origin: acceleration {ea:.2e}, dρ/dt {ed:.2e} (relative)"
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

/// Largest position (in dx), velocity (m/s) and density (kg/m³) differences between
/// two runs of the same particles, matched by identity.
fn state_difference(a: &Simulation, b: &Simulation) -> (f64, f64, f64) {
    let (pa, pb) = (a.particles(), b.particles());
    let (oa, ob) = (pa.id_order(), pb.id_order());
    let (mut dp, mut dv, mut dr) = (0.0f64, 0.0f64, 0.0f64);
    for (&i, &j) in oa.iter().zip(&ob) {
        let (i, j) = (i as usize, j as usize);
        assert_eq!(pa.id[i], pb.id[j]);
        let d =
            |x: [f64; 3], y: [f64; 3]| (0..3).map(|c| (x[c] - y[c]).powi(2)).sum::<f64>().sqrt();
        dp = dp.max(d(pa.pos[i], pb.pos[j]));
        dv = dv.max(d(pa.vel[i], pb.vel[j]));
        dr = dr.max((pa.rho[i] - pb.rho[j]).abs());
    }
    (dp / a.constants.dx, dv, dr)
}

/// Runs `steps` steps of `setup` on the CPU and, whole step resident, on the GPU, and
/// checks that the particle fields agree within f32 tolerance and the clocks within
/// 1e-5; returns the GPU run.
fn whole_step_agrees(setup: &Setup, steps: u64, what: &str) -> Simulation {
    whole_step_difference(setup, steps, what).0
}

/// [`whole_step_agrees`], returning the largest differences too (position in dx,
/// velocity, density: [`state_difference`]).
fn whole_step_difference(setup: &Setup, steps: u64, what: &str) -> (Simulation, (f64, f64, f64)) {
    let mut cpu = with_backend(setup, Backend::Cpu);
    let mut gpu = with_backend(setup, Backend::Gpu);
    assert!(
        gpu.backend_name().contains("whole step"),
        "{what}: {}",
        gpu.backend_name()
    );
    let mut drv = AtRest(0);
    cpu.advance(steps, &mut drv).unwrap();
    gpu.advance(steps, &mut drv).unwrap();
    assert_eq!(gpu.steps(), steps);
    let (dp, dv, dr) = state_difference(&cpu, &gpu);
    let speed = cpu
        .particles()
        .vel
        .iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        .fold(0.0, f64::max);
    eprintln!(
        "{what}: {} particles, {steps} steps (t = {:.4} s, GPU {:.4} s): position {dp:.2e} dx, velocity {dv:.2e} m/s of {speed:.3}, density {dr:.2e} kg/m³; GPU {:.0} bytes per particle",
        cpu.particles().len(),
        cpu.time(),
        gpu.time(),
        gpu.resident_gpu_bytes_per_particle().unwrap()
    );
    assert!(
        (cpu.time() - gpu.time()).abs() < 1e-5 * cpu.time(),
        "{what}: clocks"
    );
    assert!(dp < 1e-3, "{what}: {dp:e} dx");
    assert!(dv < 1e-3 * speed.max(0.01), "{what}: {dv:e} m/s");
    assert!(dr < 0.05, "{what}: {dr:e} kg/m³");
    (gpu, (dp, dv, dr))
}

/// Keeps the half x > `mid` of a tank and puts a symmetry plane at x = mid.
fn halve_at(tank: &mut Setup, mid: f64) {
    let p = tank.particles.pos.clone();
    tank.particles.retain(|i| p[i][0] > mid);
    tank.conditions.push(fluid_sph::DomainCondition::Mirror {
        axis: fluid_sph::Axis::X,
        position: mid,
        side: 1.0,
    });
    tank.domain = None;
}

/// The resident GPU step (binning, sort, pair terms, time step, predictor, corrector,
/// damping zones, periodic wrap, mirror planes and checks all on the GPU) against the
/// CPU backend: a 3-D dam break with walls (a second GPU run repeats it bit for bit,
/// the sort being deterministic, and so does one resumed half-way from the particles
/// read back), its half with the y = 0 symmetry plane, the
/// periodic dam-break slab with a damping zone over the column, and a still tank
/// slab halved by a symmetry plane at x = const.
#[test]
fn the_whole_step_on_the_gpu_follows_the_cpu_run() {
    if !adapter_present() {
        return;
    }
    let wide = |half| {
        let db = DamBreak::koshizuka_oka(
            8,
            Layout::ThreeD {
                width: 0.0912,
                half,
            },
        );
        db.setup(db.scheme())
    };
    let full = wide(false);
    let gpu = whole_step_agrees(&full, 120, "3-D dam break");
    // where the adapter records timestamps (lavapipe does), every stage was timed
    if let Some(t) = gpu.resident_timings() {
        eprintln!("GPU stage times over 120 steps: {t:?}");
        assert_eq!(t.steps, 120);
        assert!(t.sort > 0.0 && t.pairs > 0.0 && t.integrate > 0.0, "{t:?}");
        assert_eq!(t.body, 0.0, "no body");
        assert_eq!(t.shifting, 0.0, "no shifting");
    }
    let mut again = with_backend(&full, Backend::Gpu);
    again.advance(120, &mut AtRest(0)).unwrap();
    assert_eq!(
        again.particles(),
        gpu.particles(),
        "GPU runs repeat exactly"
    );
    // a run resumed from the particles read back half-way (as from a checkpoint)
    let mut first = with_backend(&full, Backend::Gpu);
    first.advance(60, &mut AtRest(0)).unwrap();
    let mut resumed = with_backend(&full, Backend::Gpu);
    resumed
        .restore(first.particles().clone(), first.time(), first.steps())
        .unwrap();
    resumed.advance(60, &mut AtRest(0)).unwrap();
    let (dp, _, _) = state_difference(&resumed, &gpu);
    eprintln!("resumed after 60 steps: {dp:.2e} dx from the uninterrupted GPU run");
    assert_eq!(resumed.time(), gpu.time());
    assert_eq!(
        resumed.particles(),
        gpu.particles(),
        "a resumed GPU run equals an uninterrupted one"
    );
    whole_step_agrees(
        &wide(true),
        120,
        "3-D dam break, half with a mirror at y = 0",
    );
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    let mut slab = db.setup(db.scheme());
    slab.damping.push(fluid_sph::DampingZone {
        axis: fluid_sph::Axis::X,
        start: 0.0,
        end: db.column,
        strength: 20.0,
    });
    let plain = whole_step_agrees(&slab, 150, "dam-break slab (periodic y), damping zone");
    // the start's settling, ending half-way through the run: a third off the speeds
    // then, 7 % left at the end of the collapse (CPU: 0.188 against 0.202 m/s), which
    // is 2e4 times the GPU's velocity difference from the CPU (6e-7 m/s)
    let mut settling = slab.clone();
    let mut half = with_backend(&slab, Backend::Cpu);
    half.advance(75, &mut AtRest(0)).unwrap();
    settling.scheme.settling = Some(fluid_sph::Settling {
        time: half.time(),
        rate: 100.0,
    });
    let settled = whole_step_agrees(&settling, 150, "dam-break slab, settling for 75 steps");
    let top = |s: &Simulation| {
        s.particles()
            .vel
            .iter()
            .map(|v| v[0].hypot(v[2]))
            .fold(0.0, f64::max)
    };
    assert!(
        top(&settled) < 0.95 * top(&plain),
        "settling slowed the fluid: {} against {} m/s",
        top(&settled),
        top(&plain)
    );
    // every fluid particle crossing the periodic boundary: a uniform 1 m/s along y
    // carries the fluid across the 7.3 mm slab within the run
    let mut drift = db.setup(db.scheme());
    for (v, k) in drift.particles.vel.iter_mut().zip(&drift.particles.kind) {
        if k.is_fluid() {
            v[1] = 1.0;
        }
    }
    whole_step_agrees(&drift, 150, "dam-break slab drifting across its period");
    // (gravity ramped in over its first second, as the case does)
    let tank = HydrostaticTank::adami(0.1);
    let mut still = tank.setup(tank.scheme());
    assert!(still.scheme.gravity_ramp.is_some());
    let mid = 0.5 * tank.width;
    halve_at(&mut still, mid);
    whole_step_agrees(
        &still,
        100,
        "still tank in native 2-D, half with a mirror at x = const",
    );
}

/// The still tank in native 2-D (0.05 m particles) with ghost nodes on its walls, set
/// moving in cells symmetric about its middle, and halved there by a symmetry plane at
/// x = const.
fn moving_half_tank() -> Setup {
    let tank = HydrostaticTank::adami(0.05);
    let mut still = tank.setup(tank.scheme());
    // (the case builds its walls without ghost nodes: mirrored here across the water's
    // box, the tank's inner faces)
    let ghosts = fluid_sph::setup::wall_ghost_offsets(
        &still.particles.pos,
        [0.0, f64::NEG_INFINITY, 0.0],
        [tank.width, f64::INFINITY, f64::INFINITY],
    );
    for (i, o) in ghosts.into_iter().enumerate() {
        if !still.particles.kind[i].is_fluid() {
            still.particles.ghost[i] = o;
        }
    }
    let mid = 0.5 * tank.width;
    // set moving in cells 0.4 m wide, symmetric across the plane (w = 0.2 m/s
    // cos(2π (x − mid)/0.4 m)), so the floor's ghost nodes next to the plane see a
    // density field curved across it, which only the mirrored fluid rows give (a
    // linear field mDBC's interpolation reproduces with half the support missing)
    for i in 0..still.particles.len() {
        if still.particles.kind[i].is_fluid() {
            let x = still.particles.pos[i][0] - mid;
            still.particles.vel[i][2] = 0.2 * (2.0 * std::f64::consts::PI * x / 0.4).cos();
        }
    }
    halve_at(&mut still, mid);
    still
}

/// mDBC on the resident GPU step against the CPU backend: boundary particles with ghost
/// nodes take the fluid's density there on the GPU as on the host. The 3-D dam break
/// (walls with edges and corners) halved by the y = 0 symmetry plane, the periodic
/// dam-break slab, the dam break in native 2-D (whose ghost-node system is the reduced
/// one of the plane), and the still tank in native 2-D halved at x = const, all with
/// mDBC walls.
#[test]
fn the_whole_step_with_mdbc_follows_the_cpu_run() {
    if !adapter_present() {
        return;
    }
    let mdbc = |mut s: Setup| {
        s.scheme.boundary = fluid_sph::BoundaryModel::Mdbc;
        let with_ghosts = (0..s.particles.len())
            .filter(|&i| !s.particles.kind[i].is_fluid() && s.particles.ghost[i] != [0.0; 3])
            .count();
        assert!(with_ghosts > 0, "no ghost nodes");
        s
    };
    let db = DamBreak::koshizuka_oka(
        8,
        Layout::ThreeD {
            width: 0.0912,
            half: true,
        },
    );
    whole_step_agrees(
        &mdbc(db.setup(db.scheme())),
        120,
        "3-D dam break with mDBC, half with a mirror at y = 0",
    );
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    whole_step_agrees(
        &mdbc(db.setup(db.scheme())),
        150,
        "dam-break slab (periodic y) with mDBC",
    );
    let db = DamBreak::koshizuka_oka(20, Layout::Plane);
    whole_step_agrees(
        &mdbc(db.setup(db.scheme())),
        150,
        "dam break in native 2-D with mDBC",
    );
    whole_step_agrees(
        &mdbc(moving_half_tank()),
        100,
        "still tank in native 2-D with mDBC, half with a mirror at x = const",
    );
}

/// Particle shifting on the resident GPU step (gpu/shifting.wgsl) against the CPU
/// backend's (cpu/shifting.rs): the 3-D dam break halved by the y = 0 symmetry plane
/// with the Taylor correction, the periodic dam-break slab without it, and the moving
/// still tank in native 2-D with mDBC halved at x = const (the free surface's band and both
/// planes' mirror images). Each shifted run must also move away from the unshifted one
/// by more than the agreement's tolerance (1e-3 dx) and 100 times more than the
/// backends differ, so the shift is really applied; where corrected, the correction
/// must change the velocities 10 times more than the backends differ. Where the
/// adapter records timestamps, the shifting passes are timed as a stage of their own.
#[test]
fn the_whole_step_with_shifting_follows_the_cpu_run() {
    if !adapter_present() {
        return;
    }
    let shifted = |mut s: Setup, correction: bool| {
        s.scheme.shifting = Some(2.0);
        s.scheme.shifting_correction = correction;
        s
    };
    let check = |setup: Setup, steps: u64, what: &str| {
        let (gpu, (backends, backends_v, _)) = whole_step_difference(&setup, steps, what);
        // where the adapter records timestamps, the shifting passes were timed
        if let Some(t) = gpu.resident_timings() {
            assert!(t.shifting > 0.0, "{what}: {t:?}");
        }
        let cpu_run = |shifting, correction| {
            let mut other = setup.clone();
            other.scheme.shifting = shifting;
            other.scheme.shifting_correction = correction;
            let mut sim = with_backend(&other, Backend::Cpu);
            sim.advance(steps, &mut AtRest(0)).unwrap();
            sim
        };
        if setup.scheme.shifting_correction {
            let (_, dv, _) = state_difference(&cpu_run(setup.scheme.shifting, false), &gpu);
            eprintln!("{what}: the correction changed the velocities by {dv:.2e} m/s");
            assert!(
                dv > 10.0 * backends_v,
                "{what}: the correction changed the velocities by only {dv:e} m/s (backends: {backends_v:e} m/s)"
            );
        }
        let (dp, dv, _) = state_difference(&cpu_run(None, false), &gpu);
        eprintln!("{what}: the shift moved the state by {dp:.2e} dx, {dv:.2e} m/s");
        assert!(
            dp > 1e-3 && dp > 100.0 * backends,
            "{what}: shifting changed the positions by only {dp:e} dx (backends: {backends:e} dx)"
        );
    };
    let db = DamBreak::koshizuka_oka(
        8,
        Layout::ThreeD {
            width: 0.0912,
            half: true,
        },
    );
    check(
        shifted(db.setup(db.scheme()), true),
        120,
        "3-D dam break with shifting and its correction, half with a mirror at y = 0",
    );
    let db = DamBreak::koshizuka_oka(20, Layout::Slab { layers: 1 });
    check(
        shifted(db.setup(db.scheme()), false),
        150,
        "dam-break slab (periodic y) with shifting",
    );
    let mut still = moving_half_tank();
    still.scheme.boundary = fluid_sph::BoundaryModel::Mdbc;
    check(
        shifted(still, true),
        100,
        "moving tank in native 2-D with mDBC and corrected shifting, half with a mirror at x = const",
    );
}

/// A resident GPU run that goes wrong stops with the host's message naming the step
/// and the particle: here the domain's top is put below the column's top layer, so
/// the first step finds those particles outside it.
#[test]
fn the_gpu_step_stops_on_a_particle_leaving_the_domain() {
    if !adapter_present() {
        return;
    }
    let db = DamBreak::koshizuka_oka(
        6,
        Layout::ThreeD {
            width: 0.0973,
            half: false,
        },
    );
    let mut setup = db.setup(db.scheme());
    let top = setup
        .particles
        .pos
        .iter()
        .zip(&setup.particles.kind)
        .filter(|(_, k)| k.is_fluid())
        .map(|(p, _)| p[2])
        .fold(f64::MIN, f64::max);
    let mut b = fluid_sph::Bounds::of(&setup.particles.pos).grown(0.05);
    b.hi[2] = top - 0.5 * db.dx;
    setup.domain = Some(b);
    for backend in [Backend::Cpu, Backend::Gpu] {
        let mut sim = with_backend(&setup, backend);
        let err = sim.advance(5, &mut AtRest(0)).unwrap_err().to_string();
        eprintln!("{backend:?}: {err}");
        assert!(
            err.contains("at step 1,")
                && err.contains("left the domain")
                && err.contains("Fluid particle"),
            "{err}"
        );
    }
}

/// The dam-break column with one interior fluid particle thrown at three times the
/// speed of sound, and one wall particle compressed to 1.5 ρ₀: each stops the first
/// step on the CPU and on the GPU (where there is an adapter) with the host's message
/// naming the particle, although the fluid's densities are all still in their band —
/// the blow-up of an mDBC run that the earlier checks let through looked like this.
#[test]
fn a_supersonic_particle_or_a_runaway_wall_density_stops_the_run() {
    let gpu = adapter_present();
    let db = DamBreak::koshizuka_oka(
        6,
        Layout::ThreeD {
            width: 0.0973,
            half: false,
        },
    );
    let base = db.setup(db.scheme());
    let c0 = base.scheme.speed_of_sound(base.water_depth);
    let parts = &base.particles;
    let centre = [0.5 * db.dx * 6.0, 0.05, 0.15];
    let nearest = |kind: fluid_sph::Kind| {
        (0..parts.len())
            .filter(|&i| parts.kind[i] == kind)
            .min_by(|&a, &b| {
                let d = |i: usize| {
                    (0..3)
                        .map(|k| (parts.pos[i][k] - centre[k]).powi(2))
                        .sum::<f64>()
                };
                d(a).total_cmp(&d(b))
            })
            .unwrap()
    };
    let mut fast = base.clone();
    fast.particles.vel[nearest(fluid_sph::Kind::Fluid)] = [3.0 * c0, 0.0, 0.0];
    let mut dense = base.clone();
    let rho0 = dense.scheme.density;
    dense.particles.rho[nearest(fluid_sph::Kind::Wall)] = 1.5 * rho0;
    let backends: &[Backend] = if gpu {
        &[Backend::Cpu, Backend::Gpu]
    } else {
        &[Backend::Cpu]
    };
    for &backend in backends {
        let mut sim = with_backend(&fast, backend);
        let err = sim.advance(5, &mut AtRest(0)).unwrap_err().to_string();
        eprintln!("{backend:?}: {err}");
        assert!(
            err.contains("at step 1,")
                && err.contains("Fluid particle")
                && err.contains("fluid.speed_limit"),
            "{err}"
        );
        let mut sim = with_backend(&dense, backend);
        let err = sim.advance(5, &mut AtRest(0)).unwrap_err().to_string();
        eprintln!("{backend:?}: {err}");
        assert!(
            err.contains("at step 1,")
                && err.contains("Wall particle")
                && err.contains("fluid.density_band"),
            "{err}"
        );
    }
    // Neither check fires on the column as it is.
    let mut sim = with_backend(&base, Backend::Cpu);
    sim.advance(5, &mut AtRest(0)).unwrap();
}

/// Precision of the resident state on the paper's domain size: the dam-break slab run
/// 1490 m from the origin (a wall particle left at the origin makes the grid span the
/// whole 1.5 km) follows, on the GPU, the CPU run of the same slab at the origin: the
/// positions are kept as f32 offsets from their cells, so the distance from the
/// origin costs nothing.
#[test]
fn the_whole_step_keeps_its_accuracy_1500_m_from_the_origin() {
    if !adapter_present() {
        return;
    }
    let (db, near, far) = slab_near_and_far();
    let mut cpu = with_backend(&near, Backend::Cpu);
    let mut gpu = with_backend(&far, Backend::Gpu);
    assert!(gpu.backend_name().contains("whole step"));
    // (a grid of 8.6 million keys: slow on lavapipe, so few steps; absolute f32
    // positions would be off by 1.7e-2 dx, their rounding at 1490 m, from the first)
    let steps = 24;
    cpu.advance(steps, &mut AtRest(0)).unwrap();
    gpu.advance(steps, &mut AtRest(0)).unwrap();
    let (pc, pg) = (cpu.particles(), gpu.particles());
    let mut at = vec![usize::MAX; pg.len()];
    for (k, &id) in pg.id.iter().enumerate() {
        at[id as usize] = k;
    }
    let mut worst = 0.0f64;
    for (i, &id) in pc.id.iter().enumerate() {
        let g = pg.pos[at[id as usize]];
        let c = pc.pos[i];
        let d =
            ((g[0] - 1490.0 - c[0]).powi(2) + (g[1] - c[1]).powi(2) + (g[2] - c[2]).powi(2)).sqrt();
        worst = worst.max(d);
    }
    let dx = db.dx;
    eprintln!(
        "GPU at 1490 m against the CPU at the origin after {steps} steps (t = {:.4} s): largest position difference {:.2e} dx",
        cpu.time(),
        worst / dx
    );
    assert!(worst < 1e-3 * dx, "{:e} dx", worst / dx);
}
