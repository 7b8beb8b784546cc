//! The command line: the commands, their options and the global ones (clap). What each
//! command does is in `commands/`; `main.rs` dispatches.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::commands;

#[derive(Parser)]
#[command(
    name = "hydroelastic",
    version,
    about = "Hydroelastic analysis with WCSPH and Euler-beam dry modes"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
    /// Backend of the fluid's pair terms: cpu, gpu or auto (a GPU adapter if one exists,
    /// else the CPU); overrides the case's `[fluid] backend`.
    // A string, not a value enum: `bench`'s own --backend list (which also takes
    // gpu-pairs) shares its name, and clap requires one type for both.
    #[arg(long, global = true)]
    pub(crate) backend: Option<String>,
    /// Run a case even where its memory estimate exceeds the memory this machine has
    /// available (`check`, `sweep`, `run`, `simulate` and `couple` refuse it otherwise).
    #[arg(long, global = true)]
    pub(crate) force: bool,
    /// Change a value of the case file, as if it said `key = value` in its `[table]`:
    /// `--set fluid.dx=0.125`, `--set radiation.frequencies=[1.2,1.6]` (repeatable;
    /// a bare word is a string).
    #[arg(long = "set", global = true, value_name = "TABLE.KEY=VALUE")]
    pub(crate) set: Vec<crate::case::Setting>,
}

/// The global options that change a loaded case: `--set`, `--backend` and `--force`.
pub(crate) struct Overrides {
    pub(crate) set: Vec<crate::case::Setting>,
    pub(crate) backend: Option<String>,
    pub(crate) force: bool,
}

/// What every run command takes: where to write, whether to resume, progress, threads.
#[derive(clap::Args)]
pub(crate) struct RunArgs {
    /// Output folder [out/<case name>].
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Continue from the checkpoint in the output folder.
    #[arg(long)]
    pub(crate) resume: bool,
    /// No progress display.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Worker threads [all cores].
    #[arg(long)]
    pub(crate) threads: Option<usize>,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Dry modes of the hull girder: frequencies, shapes, polynomial fits,
    /// generalised mass, stiffness and hydrostatic restoring.
    Modes {
        /// Case file (TOML) with [hull] and [beam] tables.
        case: PathBuf,
        /// Output folder [out/<case name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the JSON report to standard output instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// A fluid-only run: tanks, fluid blocks or a particle list, with ParaView output,
    /// probes and checkpoints.
    Simulate {
        /// Case file with [fluid], [run] and [tank]/[[blocks]] or [particles].
        case: PathBuf,
        #[command(flatten)]
        run: RunArgs,
    },
    /// One forced-oscillation radiation run: one mode at one frequency of the case's sweep.
    Run {
        /// Case file with [hull], [beam], [modes], [fluid] and [radiation].
        case: PathBuf,
        /// Forced mode (heave, pitch, 2VB, ...).
        #[arg(long)]
        mode: String,
        /// Frequency (rad/s), one of radiation.frequencies.
        #[arg(long)]
        omega: f64,
        /// Only the frequency's body-at-rest run (with `radiation.rest_run`; a
        /// parallel sweep runs these first).
        #[arg(long)]
        rest: bool,
        /// Simulate the job again from the start even if it has finished (a finished
        /// job is otherwise read back from its result.json).
        #[arg(long, conflicts_with = "resume")]
        rerun: bool,
        #[command(flatten)]
        run: RunArgs,
    },
    /// The main job: every (mode, frequency) of the case, then coefficients.csv,
    /// coefficients.1 and plots. Without a case, a small built-in default (a heaving
    /// 2-D rectangle at one frequency, a few minutes on a laptop).
    Sweep {
        /// Case file [the built-in default].
        case: Option<PathBuf>,
        /// Output folder [out/<case name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Jobs run at once, as child processes sharing the cores [1].
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Seconds between two reports of the running jobs' progress, with --jobs N
        /// (each job also keeps its latest line in its folder's progress.txt) [60].
        #[arg(long, default_value_t = 60.0)]
        progress_every: f64,
        /// Analyse the finished jobs again from their forces.csv with this build's
        /// analysis (after a change to it) instead of reading their result.json; runs
        /// nothing, and leaves unfinished jobs out of the tables.
        #[arg(long)]
        reanalyse: bool,
        /// Plot the coefficients on non-dimensional axes, ω√(L/g), A/(ρ∇) and
        /// B/(ρ∇√(g/L)) (L the hull's length, a section's half-breadth), instead of in SI
        /// units.
        #[arg(long)]
        nondimensional: bool,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
        /// Worker threads [all cores] (with --jobs 1).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// A two-way coupled run: the body moves through its modal equations in response
    /// to the fluid (free decay, released offsets, harmonic generalised forces).
    Couple {
        /// Case file with [hull], [fluid], [coupled] (and [beam], [modes] unless a
        /// section run).
        case: PathBuf,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Prints the derived run parameters of every job of a case and refuses an
    /// inconsistent one.
    Check {
        /// Case file.
        case: PathBuf,
    },
    /// Validations against published data.
    Validate {
        #[command(subcommand)]
        case: Validation,
    },
    /// Throughput benchmarks (particle-steps per second).
    Bench {
        #[command(subcommand)]
        case: BenchCase,
    },
}

#[derive(Subcommand)]
pub(crate) enum Validation {
    /// Adami et al. (2012) hydrostatic tank: pressure, free surface, kinetic energy.
    StillWater {
        /// Particle spacing (Adami: 0.02).
        #[arg(long, default_value_t = 0.02)]
        dx: f64,
        /// Simulated time (s).
        #[arg(long, default_value_t = 20.0)]
        duration: f64,
        /// Run as a quasi-2-D periodic slab (3-D, one particle layer, its kernel
        /// images) instead of native 2-D.
        #[arg(long)]
        slab: bool,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
    /// Koshizuka & Oka (1996) dam break: surge front against their data.
    DamBreak {
        /// Particles across the column width L.
        #[arg(long, default_value_t = 40)]
        resolution: usize,
        /// Run in 3-D (a tank as wide as the column, halved by a symmetry plane).
        #[arg(long, conflicts_with = "slab")]
        three_d: bool,
        /// Run as a quasi-2-D periodic slab (3-D, one particle layer, its kernel
        /// images) instead of native 2-D.
        #[arg(long)]
        slab: bool,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
    /// Linear standing wave in a periodic channel: period against the dispersion
    /// relation, the scheme's wave damping as an equivalent viscosity, and a laminar
    /// viscosity's added damping against Lamb's 2νk².
    StandingWave {
        /// Particle spacing (m).
        #[arg(long, default_value_t = 0.25)]
        dx: f64,
        /// Wavelength (m) [9.817: T = 2.5 s, the radiated wave of the heave-rectangle
        /// case at ω' = 0.8].
        #[arg(long, default_value_t = 9.817)]
        wavelength: f64,
        /// Surface amplitude (m).
        #[arg(long, default_value_t = 0.05)]
        amplitude: f64,
        /// Periods to run after the start.
        #[arg(long, default_value_t = 8.0)]
        periods: f64,
        /// Laminar viscosity ν (m²/s) for a second run; 0: none.
        #[arg(long, default_value_t = 0.0)]
        viscosity: f64,
        /// Run as a quasi-2-D periodic slab (3-D, one particle layer, its kernel
        /// images) instead of native 2-D.
        #[arg(long)]
        slab: bool,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
    /// 2-D heaving rectangle B/T = 2: added mass, damping and radiated wave against
    /// potential flow (shared/reference/README.md §4).
    HeaveRectangle {
        /// Particle spacing [the case's, 0.1 m = T/10].
        #[arg(long)]
        dx: Option<f64>,
        /// Run as a quasi-2-D periodic slab (3-D, one particle layer, its kernel
        /// images) instead of native 2-D.
        #[arg(long)]
        slab: bool,
        /// Non-dimensional frequencies ω' = ω √(B/2g).
        #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [0.6, 0.8, 1.0])]
        omega: Vec<f64>,
        /// Output folder (jobs already finished there are not rerun).
        #[arg(long, default_value = "out/heave-rectangle")]
        out: PathBuf,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
    /// Resolution study of 2-D sections' heave coefficients: the sharp rectangle B/T = 2
    /// and the section with bilges rounded to T/2 (or the cases given) at dx = T/n,
    /// small amplitude, in deep water; a', b' and the wave damping per dx, their
    /// observed order of convergence, Richardson limit, and a log-log plot of the error
    /// against potential flow.
    Convergence {
        /// Particles across the draft, one run per value (dx = T/n).
        #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [4, 8, 12, 16])]
        resolution: Vec<usize>,
        /// Non-dimensional frequencies ω' = ω √(B/2g).
        #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [0.6, 0.8, 1.0])]
        omega: Vec<f64>,
        /// Motion amplitude q_a (m) [0.025: KC = 2π q_a/B = 0.08 for B = 2 m].
        #[arg(long, default_value_t = 0.025)]
        amplitude: f64,
        /// Section cases to study instead of the two built-in ones (each a 2-D section
        /// case with a [reference] table).
        #[arg(long)]
        case: Vec<PathBuf>,
        /// Output folder (finished jobs there are read back, interrupted ones resume).
        #[arg(long, default_value = "out/convergence")]
        out: PathBuf,
        /// Worker threads [all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
    /// Free heave decay of a floating box section (cases/heave-decay.toml) against a
    /// forced heave run at the frequency it oscillates at: period against
    /// 2π√((m + A33)/C33) and logarithmic decrement against B33.
    HeaveDecay {
        /// Particle spacing [the case's, 0.2 m = T/5].
        #[arg(long)]
        dx: Option<f64>,
        /// Length of the coupled run (s) [the case's, 22 s].
        #[arg(long)]
        duration: Option<f64>,
        /// Output folder (the forced run is not rerun when finished there).
        #[arg(long, default_value = "out/heave-decay")]
        out: PathBuf,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
    /// Free decay of the barge's 2VB mode in water (cases/barge-2vb-decay.toml) against
    /// a forced 2VB run at the frequency it oscillates at: the wet frequency against
    /// √((k + C)/(m + A_2VB,2VB(ω))).
    #[command(name = "wet-2vb")]
    Wet2vb {
        /// A variant of cases/barge-2vb-decay.toml (another hold, settling or tank) to
        /// run instead of that case, which is built in.
        #[arg(long)]
        case: Option<PathBuf>,
        /// Particle spacing [the case's, draft/3].
        #[arg(long)]
        dx: Option<f64>,
        /// Length of the coupled run (s) [the case's, 35 s].
        #[arg(long)]
        duration: Option<f64>,
        /// Output folder (finished runs there are not repeated).
        #[arg(long, default_value = "out/wet-2vb")]
        out: PathBuf,
        /// No progress display.
        #[arg(long)]
        quiet: bool,
    },
}

#[derive(Subcommand)]
pub(crate) enum BenchCase {
    /// A 2-D section run in native 2-D against the quasi-2-D periodic slab: the
    /// default case at dx = T/4 and T/8, wall seconds per simulated second and their
    /// ratio (CPU).
    Section {
        /// Particles across the draft, one run each [4, 8].
        #[arg(long, num_args = 1.., value_delimiter = ',', default_values_t = [4, 8])]
        resolution: Vec<usize>,
        /// Simulated seconds per run.
        #[arg(long, default_value_t = 1.0)]
        duration: f64,
        /// Worker threads [all cores].
        #[arg(long)]
        threads: Option<usize>,
    },
    /// The reference code's 171,496-particle dam break of shared/bench/.
    DamBreak {
        /// The particle file.
        #[arg(long, default_value = "../shared/bench/dambreak-171k-particles.csv.gz")]
        particles: PathBuf,
        /// Steps to run (the reference run has 112).
        #[arg(long, default_value_t = 112)]
        steps: u64,
        /// Worker threads [all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Backends to time, e.g. cpu,gpu; gpu-pairs is the GPU evaluating only the pair
        /// terms (the host integrating) [cpu, and gpu when an adapter exists].
        #[arg(long, num_args = 1.., value_delimiter = ',')]
        backend: Vec<String>,
        #[command(flatten)]
        shifting: commands::bench::BenchShifting,
    },
    /// A 3-D dam break of about the paper's particle count (4 million by default).
    Large {
        /// Particles to aim for.
        #[arg(long, default_value_t = 4_000_000)]
        particles: usize,
        /// Steps to run.
        #[arg(long, default_value_t = 10)]
        steps: u64,
        /// Worker threads [all cores].
        #[arg(long)]
        threads: Option<usize>,
        /// Backends to time, e.g. cpu,gpu; gpu-pairs is the GPU evaluating only the pair
        /// terms (the host integrating) [cpu, and gpu when an adapter exists].
        #[arg(long, num_args = 1.., value_delimiter = ',')]
        backend: Vec<String>,
        #[command(flatten)]
        shifting: commands::bench::BenchShifting,
    },
}

impl Command {
    /// The worker threads the command asks for (`--threads`), if any.
    pub(crate) fn threads(&self) -> Option<usize> {
        match self {
            Command::Simulate { run, .. }
            | Command::Run { run, .. }
            | Command::Couple { run, .. } => run.threads,
            Command::Sweep { threads, .. } => *threads,
            Command::Validate {
                case: Validation::Convergence { threads, .. },
            } => *threads,
            Command::Bench {
                case:
                    BenchCase::DamBreak { threads, .. }
                    | BenchCase::Large { threads, .. }
                    | BenchCase::Section { threads, .. },
            } => *threads,
            _ => None,
        }
    }
}
