//! `hydroelastic bench ...`: throughput figures per backend.
//!
//! * `dam-break`: the reference WCSPH code's own 171,496-particle dam break
//!   (`shared/bench/`), run with its formulation — h = √3 dp, α = 0.1, Molteni δ = 0.1,
//!   DBC, symplectic, CFL 0.2 — for a fixed number of steps;
//! * `large`: a 3-D Koshizuka–Oka dam break refined to about the paper's particle count
//!   (4 million by default), same formulation.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};

use fluid_sph::cases::{DamBreak, Layout};
use fluid_sph::gpu::Backend;
use fluid_sph::{AtRest, DensityDiffusion, LinearBody, SchemeSpec, Setup, Simulation};

/// Particle spacing of the bench case (m).
const DP: f64 = 0.0085;

/// Particle shifting for a bench case (`--shifting`, `--shifting-correction`), so its
/// cost can be timed per backend; none by default, as in the reference formulation.
#[derive(Debug, Clone, Copy, Default, PartialEq, clap::Args)]
pub struct BenchShifting {
    /// Particle shifting with this coefficient A (as `fluid.shifting`, e.g. 2) [off].
    #[arg(long)]
    pub shifting: Option<f64>,
    /// With --shifting, its Taylor correction too (as `fluid.shifting_correction`).
    #[arg(long)]
    pub shifting_correction: bool,
}

impl BenchShifting {
    /// Sets the shifting of `setup`'s scheme, refusing what the scheme would refuse with
    /// the option's name.
    fn apply(&self, setup: &mut Setup) -> Result<()> {
        setup.scheme.shifting = self.shifting;
        setup.scheme.shifting_correction = self.shifting_correction;
        setup
            .scheme
            .validate()
            .context("--shifting / --shifting-correction")?;
        if let Some(a) = self.shifting {
            let correction = if self.shifting_correction {
                " with its Taylor correction"
            } else {
                ""
            };
            println!("particle shifting: A = {a}{correction}");
        }
        Ok(())
    }
}

/// A backend to time: `whole_step` false is the GPU evaluating only the pair terms
/// (`fluid.gpu_whole_step = false`), named `gpu-pairs` on the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchBackend {
    /// The backend.
    pub backend: Backend,
    /// The whole step on the GPU where the case allows it.
    pub whole_step: bool,
}

/// The backends a bench runs: the list given, or the CPU and, when an adapter exists,
/// the GPU.
pub fn backends(list: &[String]) -> Result<Vec<BenchBackend>> {
    let whole = |backend| BenchBackend {
        backend,
        whole_step: true,
    };
    if list.is_empty() {
        let mut v = vec![whole(Backend::Cpu)];
        if fluid_sph::gpu::GpuContext::adapter_present() {
            v.push(whole(Backend::Gpu));
        }
        return Ok(v);
    }
    list.iter()
        .map(|s| match s.as_str() {
            "gpu-pairs" => Ok(BenchBackend {
                backend: Backend::Gpu,
                whole_step: false,
            }),
            other => other
                .parse::<Backend>()
                .map(whole)
                .map_err(|e| anyhow::anyhow!("{e} (or gpu-pairs)")),
        })
        .collect()
}

fn reference_scheme(dx: f64) -> SchemeSpec {
    let mut scheme = SchemeSpec::with_dx(dx);
    scheme.h_coefficient = 3f64.sqrt();
    scheme.alpha = 0.1;
    scheme.density_diffusion = DensityDiffusion::Molteni;
    scheme.delta = 0.1;
    scheme
}

/// Times `steps` steps of `setup` on each backend and prints the figures.
fn time_backends(setup: &Setup, steps: u64, backends: &[BenchBackend]) -> Result<()> {
    let n = setup.particles.len();
    let mut rates = Vec::new();
    for &BenchBackend {
        backend: b,
        whole_step,
    } in backends
    {
        let mut s = setup.clone();
        s.scheme.backend = b;
        s.scheme.gpu_whole_step = whole_step;
        let mut sim = Simulation::new(s).map_err(anyhow::Error::from)?;
        let mut drv = AtRest(0);
        // one untimed step builds the buffers
        sim.step(&mut drv).map_err(anyhow::Error::from)?;
        let start = Instant::now();
        sim.advance(steps - 1, &mut drv)
            .map_err(anyhow::Error::from)?;
        let wall = start.elapsed().as_secs_f64();
        let timed = steps - 1;
        let ps = n as f64 * timed as f64 / wall;
        let (nb, cand) = sim.neighbour_statistics();
        let neighbours = if cand > 0.0 {
            format!("{nb:.1} (candidates examined: {cand:.1})")
        } else {
            "not counted on this backend".to_string()
        };
        println!("backend: {}", sim.backend_name());
        println!(
            "  steps: {steps} (first untimed), simulated time {:.6} s, wall {wall:.3} s",
            sim.time()
        );
        if b == Backend::Cpu {
            println!("  simd: {}", fluid_sph::cpu::pairs::simd_level());
        }
        println!("  particle-steps/s: {ps:.4e}");
        println!("  particle-RHS/s: {:.4e}", 2.0 * ps);
        println!("  neighbours per fluid particle: {neighbours}");
        println!(
            "  host bytes per particle: {:.0}",
            sim.memory_bytes() as f64 / n as f64
        );
        if let Some(bytes) = sim.resident_gpu_bytes_per_particle() {
            println!(
                "  GPU bytes per particle: {bytes:.0} (the whole state, the pair kernel's inputs and outputs, the sort's scratch)"
            );
        } else if b != Backend::Cpu && sim.backend_name().starts_with("gpu") {
            println!(
                "  GPU bytes per particle: {} (pair stage: inputs and outputs; the state stays on the host)",
                fluid_sph::gpu::pairs::GpuPairs::BYTES_PER_ENTRY
            );
        }
        if let Some(t) = sim.resident_timings()
            && t.steps > 0
        {
            let per = 1e3 / t.steps as f64;
            let sum = t.sort + t.pairs + t.integrate + t.body + t.shifting;
            println!(
                "  GPU time per step by stage (timestamps): sort {:.3} ms, pair terms {:.3} ms, integration {:.3} ms, body {:.3} ms, shifting {:.3} ms; together {:.3} ms of {:.3} ms wall",
                t.sort * per,
                t.pairs * per,
                t.integrate * per,
                t.body * per,
                t.shifting * per,
                sum * per,
                1e3 * wall / timed as f64
            );
        }
        if let Some(t) = sim.gpu_timings()
            && t.evaluations > 0
        {
            let per = 1e3 / t.evaluations as f64;
            let step = 1e3 * wall / timed as f64;
            println!(
                "  GPU pair stage per evaluation: pack + upload {:.2} ms, dispatch + read-back {:.2} ms (a step: {step:.2} ms, two evaluations)",
                t.upload * per,
                t.compute * per
            );
            match t.kernel {
                Some(k) if k > 0.0 => println!(
                    "  GPU pair kernel alone (timestamps): {:.3} ms per evaluation, {:.3e} particle-RHS/s",
                    k * per,
                    n as f64 * t.evaluations as f64 / k
                ),
                _ => println!("  GPU pair kernel alone: the adapter records no timestamps"),
            }
        }
        rates.push((sim.backend_name(), ps));
    }
    if rates.len() > 1 {
        for (name, r) in &rates[1..] {
            println!("ratio {name} / {}: {:.2}", rates[0].0, r / rates[0].1);
        }
    }
    Ok(())
}

/// The 171k dam break of `shared/bench/`.
pub fn dam_break(
    particles: &Path,
    steps: u64,
    backends: &[BenchBackend],
    shifting: &BenchShifting,
) -> Result<()> {
    let tables = crate::case::FluidTables {
        particles: Some(crate::case::ParticleFileSpec {
            csv: particles.to_path_buf(),
        }),
        ..Default::default()
    };
    let mut scheme = reference_scheme(DP);
    // c0 = 20 √(g · 0.289) as in the reference case (bench README)
    scheme.sound_speed = Some(20.0 * (9.81f64 * 0.289).sqrt());
    let setup = tables.setup(&scheme, Path::new("")).with_context(|| {
        format!(
            "reading the bench particles {} (use --particles)",
            particles.display()
        )
    })?;
    let mut setup = Setup {
        body: LinearBody::default(),
        ..setup
    };
    shifting.apply(&mut setup)?;
    println!(
        "case: DualSPHysics 01_DamBreak, {} particles (dp = {DP} m)",
        setup.particles.len()
    );
    println!("threads: {}", rayon::current_num_threads());
    time_backends(&setup, steps, backends)
}

/// A 3-D Koshizuka–Oka dam break (tank as wide as the column is long, full width)
/// refined to about `target` particles.
pub fn large(
    target: usize,
    steps: u64,
    backends: &[BenchBackend],
    shifting: &BenchShifting,
) -> Result<()> {
    let layout = Layout::ThreeD {
        width: 0.146,
        half: false,
    };
    let build = |res: usize| {
        let db = DamBreak::koshizuka_oka(res, layout);
        let mut scheme = db.scheme();
        let base = reference_scheme(scheme.dx);
        scheme.h_coefficient = base.h_coefficient;
        scheme.alpha = base.alpha;
        scheme.density_diffusion = base.density_diffusion;
        scheme.delta = base.delta;
        db.setup(scheme)
    };
    // particle count grows as the resolution cubed
    let trial = 12;
    let n0 = build(trial).particles.len();
    let res = ((trial as f64) * (target as f64 / n0 as f64).cbrt())
        .round()
        .max(4.0) as usize;
    let mut setup = build(res);
    shifting.apply(&mut setup)?;
    println!(
        "case: 3-D Koshizuka & Oka dam break, L/{res}, {} particles (target {target})",
        setup.particles.len()
    );
    println!("threads: {}", rayon::current_num_threads());
    time_backends(&setup, steps, backends)
}
