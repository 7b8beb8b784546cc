//! `hydroelastic`: hydroelastic analysis of ships and floating structures — dry modes
//! of the hull girder, forced-oscillation WCSPH radiation runs and coupled runs.

mod builtin;
mod case;
mod cli;
mod coefficient_plots;
mod commands;
mod plot;
mod progress;
mod runner;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;

use case::{Case, CaseKind};
use cli::{BenchCase, Cli, Command, Overrides, RunArgs, Validation};

/// Applies `--set`, `--backend` and `--force` to a loaded case.
fn apply_overrides(case: &mut Case, overrides: &Overrides) -> anyhow::Result<()> {
    *case = case.with_settings(&overrides.set)?;
    case.force_memory = overrides.force;
    if let Some(b) = &overrides.backend {
        let b: fluid_sph::gpu::Backend =
            b.parse().map_err(|e| anyhow::anyhow!("--backend: {e}"))?;
        let mut fluid = case.fluid()?.clone();
        fluid.backend = b;
        case.fluid = Some(fluid);
    }
    Ok(())
}

/// Loads a case for a run command: `--backend` and `--force` applied, output folder.
fn prepare_run(
    path: &std::path::Path,
    run: &RunArgs,
    overrides: &Overrides,
) -> anyhow::Result<(Case, PathBuf)> {
    let mut case = Case::load(path)?;
    apply_overrides(&mut case, overrides)?;
    let out = run.out.clone().unwrap_or_else(|| default_out(&case));
    Ok((case, out))
}

/// Refuses `--set` on a command that has no case or scheme to change, rather than
/// running as if it had been applied.
fn refuse_settings(overrides: &Overrides, command: &str) -> anyhow::Result<()> {
    match overrides.set.first() {
        Some(s) => anyhow::bail!(
            "--set {s}: `{command}` runs a fixed benchmark and takes no --set (its options say what it varies)"
        ),
        None => Ok(()),
    }
}

fn set_threads(threads: Option<usize>) -> anyhow::Result<()> {
    if let Some(n) = threads {
        if n == 0 {
            anyhow::bail!("--threads must be at least 1");
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()?;
    }
    Ok(())
}

fn default_out(case: &Case) -> PathBuf {
    PathBuf::from("out").join(case.stem())
}

fn run(cli: Cli) -> anyhow::Result<()> {
    let overrides = Overrides {
        set: cli.set,
        backend: cli.backend,
        force: cli.force,
    };
    match cli.command {
        Command::Modes { case, out, json } => {
            let mut case = Case::load(&case)?;
            apply_overrides(&mut case, &overrides)?;
            let out = out.unwrap_or_else(|| default_out(&case));
            commands::modes::run(&case, &out, json)?;
        }
        Command::Simulate { case, run } => {
            let (case, out) = prepare_run(&case, &run, &overrides)?;
            commands::simulate::run(&case, &out, run.resume, run.quiet)?;
        }
        Command::Run {
            case,
            mode,
            omega,
            rest,
            rerun,
            run,
        } => {
            let (case, out) = prepare_run(&case, &run, &overrides)?;
            commands::radiation::refuse_inconsistent(&case, Some((&mode, omega)))?;
            if rest {
                commands::radiation::run_rest(&case, &mode, omega, &out, run.quiet)?;
            } else {
                commands::radiation::run_one(
                    &case, &mode, omega, &out, run.resume, rerun, run.quiet,
                )?;
            }
        }
        Command::Sweep {
            case,
            out,
            jobs,
            progress_every,
            reanalyse,
            nondimensional,
            quiet,
            threads: _,
        } => {
            if jobs == 0 {
                anyhow::bail!("--jobs must be at least 1");
            }
            let report_every = std::time::Duration::try_from_secs_f64(progress_every)
                .ok()
                .filter(|d| !d.is_zero())
                .ok_or_else(|| {
                    anyhow::anyhow!(
                        "--progress-every = {progress_every}: the seconds between reports must be a positive number"
                    )
                })?;
            let parallel = commands::radiation::Parallel { jobs, report_every };
            let mut loaded = match &case {
                Some(p) => Case::load(p)?,
                None => builtin::parse(builtin::DEFAULT_CASE, "default.toml")?,
            };
            apply_overrides(&mut loaded, &overrides)?;
            let out = out.unwrap_or_else(|| default_out(&loaded));
            if case.is_none() {
                builtin::attach_reference(&mut loaded, &out)?;
            }
            commands::radiation::refuse_inconsistent(&loaded, None)?;
            commands::radiation::sweep(
                &loaded,
                case.as_deref(),
                &out,
                parallel,
                commands::radiation::SweepOptions {
                    reanalyse,
                    nondimensional,
                    quiet,
                },
            )?;
        }
        Command::Couple { case, run } => {
            let (case, out) = prepare_run(&case, &run, &overrides)?;
            commands::coupled::run(&case, &out, run.resume, run.quiet)?;
        }
        Command::Check { case } => {
            let mut case = Case::load(&case)?;
            apply_overrides(&mut case, &overrides)?;
            match case.kind()? {
                CaseKind::Radiation => commands::radiation::check(&case)?,
                CaseKind::Coupled => commands::coupled::check(&case)?,
                CaseKind::Fluid => commands::simulate::check(&case)?,
                CaseKind::Modes => commands::modes::check(&case)?,
            }
        }
        Command::Validate { case } => match case {
            Validation::StillWater {
                dx,
                duration,
                slab,
                quiet,
            } => {
                commands::validate::still_water(dx, duration, slab, &overrides.set, quiet)?;
            }
            Validation::StandingWave {
                dx,
                wavelength,
                amplitude,
                periods,
                viscosity,
                slab,
                quiet,
            } => {
                for (name, v) in [
                    ("--dx", dx),
                    ("--wavelength", wavelength),
                    ("--amplitude", amplitude),
                    ("--periods", periods),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        anyhow::bail!("{name} must be positive (got {v})");
                    }
                }
                if !(viscosity.is_finite() && viscosity >= 0.0) {
                    anyhow::bail!("--viscosity must be ≥ 0 m²/s (got {viscosity})");
                }
                if wavelength < 8.0 * dx {
                    anyhow::bail!(
                        "--wavelength {wavelength} is under 8 particle spacings (--dx {dx}): the wave would not be resolved"
                    );
                }
                commands::validate::standing_wave(
                    commands::validate::WaveRun {
                        dx,
                        wavelength,
                        amplitude,
                        periods,
                        slab,
                    },
                    viscosity,
                    &overrides.set,
                    quiet,
                )?;
            }
            Validation::DamBreak {
                resolution,
                three_d,
                slab,
                quiet,
            } => {
                if resolution < 4 {
                    anyhow::bail!("--resolution must be at least 4 particles across the column");
                }
                let layout = if three_d {
                    fluid_sph::cases::Layout::ThreeD {
                        width: 0.146,
                        half: true,
                    }
                } else if slab {
                    fluid_sph::cases::Layout::Slab { layers: 1 }
                } else {
                    fluid_sph::cases::Layout::Plane
                };
                commands::validate::dam_break(resolution, layout, &overrides.set, quiet)?;
            }
            Validation::HeaveRectangle {
                dx,
                slab,
                omega,
                out,
                quiet,
            } => {
                commands::validate::heave_rectangle(dx, slab, &omega, &out, &overrides.set, quiet)?;
            }
            Validation::Convergence {
                resolution,
                omega,
                amplitude,
                case,
                out,
                threads: _,
                quiet,
            } => {
                let mut cases = if case.is_empty() {
                    commands::convergence::builtin_cases()?
                } else {
                    case.iter()
                        .map(|p| {
                            Ok(commands::convergence::StudyCase {
                                label: p
                                    .file_stem()
                                    .map_or("case".into(), |s| s.to_string_lossy().into_owned()),
                                case: Case::load(p)?,
                                embedded_reference: None,
                            })
                        })
                        .collect::<anyhow::Result<Vec<_>>>()?
                };
                for c in &mut cases {
                    apply_overrides(&mut c.case, &overrides)?;
                }
                commands::convergence::run(
                    cases,
                    &commands::convergence::Study {
                        resolutions: resolution,
                        omega_primes: omega,
                        amplitude,
                        out,
                        quiet,
                    },
                )?;
            }
            Validation::HeaveDecay {
                dx,
                duration,
                out,
                quiet,
            } => {
                commands::validate::heave_decay(dx, duration, &out, &overrides.set, quiet)?;
            }
            Validation::Wet2vb {
                case,
                dx,
                duration,
                out,
                quiet,
            } => {
                commands::validate::wet_2vb(
                    case.as_deref(),
                    dx,
                    duration,
                    &out,
                    &overrides.set,
                    quiet,
                )?;
            }
        },
        Command::Bench {
            case:
                BenchCase::DamBreak {
                    particles,
                    steps,
                    threads: _,
                    backend,
                    shifting,
                },
        } => {
            refuse_settings(&overrides, "bench dam-break")?;
            let b = commands::bench::backends(&backend)?;
            commands::bench::dam_break(&particles, steps.max(2), &b, &shifting)?;
        }
        Command::Bench {
            case:
                BenchCase::Large {
                    particles,
                    steps,
                    threads: _,
                    backend,
                    shifting,
                },
        } => {
            refuse_settings(&overrides, "bench large")?;
            let b = commands::bench::backends(&backend)?;
            commands::bench::large(particles, steps.max(2), &b, &shifting)?;
        }
        Command::Bench {
            case:
                BenchCase::Section {
                    resolution,
                    duration,
                    threads: _,
                },
        } => commands::bench_section::section(&resolution, duration, &overrides.set)?,
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The command runs on one of the pool's worker threads, so that the solver's
    // parallel loops start there and the workers steal from it, instead of the main
    // thread handing every loop to the pool and sleeping until it is done (a thread
    // switch per loop, a quarter of a small 2-D run's time on one thread).
    let outcome = set_threads(cli.command.threads()).and_then(|()| rayon::scope(|_| run(cli)));
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
