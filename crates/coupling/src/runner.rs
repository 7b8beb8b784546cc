//! Drives a simulation to its end time: ParaView files at an interval (with a `.pvd`
//! time series), CSV series (probes, body forces, ...), atomic checkpoints and resuming
//! from them, progress reported to the caller's display, and a clean stop that keeps
//! every output when the run goes unstable.
//!
//! CSV series are truncated back to their length at the checkpoint on resume, so a
//! resumed run's files equal an uninterrupted run's.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::CouplingError;
use fluid_sph::checkpoint::Checkpoint;
use fluid_sph::{BodyDriver, Simulation, StepInfo};

/// Where a run reports its progress (a terminal bar, a log line, a status file).
pub trait RunProgress {
    /// The state after a step.
    fn update(&mut self, steps: u64, t: f64);
    /// The run ended: "finished", "stopped unstable (...)".
    fn finish_as(&mut self, outcome: &str);
}

/// An I/O error as the run's, naming what it was doing.
fn io_error(doing: &str, e: std::io::Error) -> CouplingError {
    CouplingError::Io(format!("{doing}: {e}"))
}

/// What and when to write.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPlan {
    /// End time (s).
    pub end_time: f64,
    /// VTK interval (s), if any.
    pub vtk_interval: Option<f64>,
    /// Checkpoint interval (s of simulated time), if any.
    pub checkpoint_interval: Option<f64>,
    /// Show progress.
    pub progress: bool,
    /// Label for progress and messages.
    pub label: String,
}

/// A CSV file the run appends rows to.
struct Series {
    path: PathBuf,
    writer: BufWriter<File>,
}

/// Rows for the run's CSV series, by the index they were registered with.
pub struct Recorder {
    series: Vec<Series>,
}

impl Recorder {
    /// Appends one row to series `k`.
    pub fn row(&mut self, k: usize, values: &[f64]) -> Result<(), CouplingError> {
        let s = &mut self.series[k];
        let line: Vec<String> = values.iter().map(|v| format!("{v:.10e}")).collect();
        writeln!(s.writer, "{}", line.join(","))
            .map_err(|e| io_error(&format!("writing {}", s.path.display()), e))
    }

    fn flush(&mut self) -> Result<Vec<u64>, CouplingError> {
        self.series
            .iter_mut()
            .map(|s| {
                let failed = |e| io_error(&format!("writing {}", s.path.display()), e);
                s.writer.flush().map_err(failed)?;
                Ok(s.writer.get_ref().metadata().map_err(failed)?.len())
            })
            .collect()
    }
}

/// The runner's own state, saved in checkpoints.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct RunnerState {
    next_vtk: f64,
    vtk_index: usize,
    vtk_files: Vec<(f64, String)>,
    next_checkpoint: f64,
    series_lengths: Vec<u64>,
    driver: Vec<u8>,
}

/// A driver whose state can be saved in a checkpoint.
pub trait SavedDriver: BodyDriver {
    /// The state to save.
    fn save(&self) -> Vec<u8> {
        Vec::new()
    }
    /// Restores a saved state.
    fn load(&mut self, _state: &[u8]) -> Result<(), CouplingError> {
        Ok(())
    }
}

impl SavedDriver for fluid_sph::AtRest {}
impl SavedDriver for crate::forcing::ForcedMotion {}
impl<F: FnMut(f64) -> fluid_sph::Kinematics> SavedDriver for fluid_sph::Prescribed<F> {}

/// The runner.
pub struct Runner {
    out: PathBuf,
    plan: RunPlan,
    recorder: Recorder,
    state: RunnerState,
}

/// Name of the checkpoint file in the output folder.
pub const CHECKPOINT: &str = "checkpoint.bin";

impl Runner {
    /// Prepares the output folder and the CSV series (file name, header). With `resume`,
    /// the checkpoint in `out` is loaded into `sim` and `driver`, and the series are cut
    /// back to their length at that checkpoint.
    pub fn new(
        out: &Path,
        plan: RunPlan,
        series: &[(&str, Vec<String>)],
        sim: &mut Simulation,
        driver: &mut dyn SavedDriver,
        resume: bool,
    ) -> Result<Self, CouplingError> {
        std::fs::create_dir_all(out)
            .map_err(|e| io_error(&format!("cannot create {}", out.display()), e))?;
        let mut state = RunnerState::default();
        let ck = out.join(CHECKPOINT);
        if resume {
            if !ck.exists() {
                return Err(CouplingError::Io(format!(
                    "--resume: no checkpoint {} to resume from",
                    ck.display()
                )));
            }
            let c = Checkpoint::read(&ck)?;
            state = serde_json::from_slice(&c.extra).map_err(|e| {
                CouplingError::Io(format!("{}: the runner's state: {e}", ck.display()))
            })?;
            sim.restore(c.particles, c.time, c.step)?;
            driver.load(&state.driver)?;
        }
        if resume {
            // every series must have the columns this run writes before any is cut back
            for (name, header) in series {
                let path = out.join(name);
                let f = File::open(&path).map_err(|e| {
                    io_error(&format!("--resume: {} is missing", path.display()), e)
                })?;
                let mut first = String::new();
                std::io::BufRead::read_line(&mut std::io::BufReader::new(f), &mut first)
                    .map_err(|e| io_error(&format!("reading {}", path.display()), e))?;
                let wanted = header.join(",");
                if first.trim_end() != wanted {
                    return Err(CouplingError::Io(format!(
                        "--resume: {} has the columns `{}` where this run writes `{wanted}`: \
                         it was started by another build or from a case with other outputs; \
                         resume it with those, or start it again without --resume",
                        path.display(),
                        first.trim_end()
                    )));
                }
            }
        }
        let mut opened = Vec::new();
        for (k, (name, header)) in series.iter().enumerate() {
            let path = out.join(name);
            let writer = if resume {
                let cannot_open = |e| io_error(&format!("cannot open {}", path.display()), e);
                let f = OpenOptions::new()
                    .write(true)
                    .open(&path)
                    .map_err(cannot_open)?;
                let len = *state.series_lengths.get(k).ok_or_else(|| {
                    CouplingError::Io(format!(
                        "{}: the checkpoint lists fewer series than the case writes",
                        ck.display()
                    ))
                })?;
                f.set_len(len).map_err(|e| {
                    io_error(
                        &format!("cannot cut {} back to its checkpoint", path.display()),
                        e,
                    )
                })?;
                let f = OpenOptions::new()
                    .append(true)
                    .open(&path)
                    .map_err(cannot_open)?;
                BufWriter::new(f)
            } else {
                let cannot_create = |e| io_error(&format!("cannot create {}", path.display()), e);
                let mut w = BufWriter::new(File::create(&path).map_err(cannot_create)?);
                writeln!(w, "{}", header.join(",")).map_err(cannot_create)?;
                w
            };
            opened.push(Series { path, writer });
        }
        Ok(Self {
            out: out.to_path_buf(),
            plan,
            recorder: Recorder { series: opened },
            state,
        })
    }

    fn write_vtk(&mut self, sim: &Simulation) -> Result<(), CouplingError> {
        let dir = self.out.join("vtk");
        std::fs::create_dir_all(&dir)
            .map_err(|e| io_error(&format!("cannot create the folder {}", dir.display()), e))?;
        let name = format!("particles_{:05}.vtu", self.state.vtk_index);
        fluid_sph::vtk::write_vtu(
            &dir.join(&name),
            sim.particles(),
            &sim.constants.eos,
            sim.time(),
        )?;
        self.state
            .vtk_files
            .push((sim.time(), format!("vtk/{name}")));
        self.state.vtk_index += 1;
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
        );
        for (t, f) in &self.state.vtk_files {
            pvd.push_str(&format!("<DataSet timestep=\"{t}\" file=\"{f}\"/>\n"));
        }
        pvd.push_str("</Collection>\n</VTKFile>\n");
        fluid_sph::files::write_atomic(&self.out.join("particles.pvd"), pvd.as_bytes())?;
        Ok(())
    }

    fn write_checkpoint(
        &mut self,
        sim: &Simulation,
        driver: &dyn SavedDriver,
    ) -> Result<(), CouplingError> {
        self.state.series_lengths = self.recorder.flush()?;
        self.state.driver = driver.save();
        let c = Checkpoint {
            time: sim.time(),
            step: sim.steps(),
            particles: sim.particles().clone(),
            extra: serde_json::to_vec(&self.state)
                .map_err(|e| CouplingError::Io(format!("the runner's state: {e}")))?,
        };
        Ok(c.write(&self.out.join(CHECKPOINT))?)
    }

    /// The plan the runner follows.
    pub fn plan(&self) -> &RunPlan {
        &self.plan
    }

    /// The output folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Runs to the end time, calling `after_step` after each step with the step's
    /// information and reporting to `progress`. An unstable run stops with its message;
    /// the outputs written so far stay, and the failing state is written to
    /// `failed.vtu` for inspection.
    pub fn run<E: From<CouplingError> + std::fmt::Display>(
        &mut self,
        sim: &mut Simulation,
        driver: &mut dyn SavedDriver,
        progress: &mut dyn RunProgress,
        after_step: &mut dyn FnMut(&StepInfo, &mut Simulation, &mut Recorder) -> Result<(), E>,
    ) -> Result<RunSummary, E> {
        let start = Instant::now();
        let steps_start = sim.steps();
        let n = sim.particles().len();
        if sim.steps() == 0 {
            if self.plan.vtk_interval.is_some() {
                self.write_vtk(sim)?;
                self.state.next_vtk = self.plan.vtk_interval.unwrap_or(f64::MAX);
            }
            self.state.next_checkpoint = self.plan.checkpoint_interval.unwrap_or(f64::MAX);
        }
        while sim.time() < self.plan.end_time {
            let info = match sim.step(driver) {
                Ok(info) => info,
                Err(e) => {
                    self.recorder.flush()?;
                    let failed = self.out.join("failed.vtu");
                    let _ = fluid_sph::vtk::write_vtu(
                        &failed,
                        sim.particles(),
                        &sim.constants.eos,
                        sim.time(),
                    );
                    progress.finish_as(&format!("stopped unstable ({})", one_line(&e.to_string())));
                    return Err(CouplingError::Analysis(format!(
                        "{}: {e}\nthe outputs written up to t = {:.4} s are kept in {}; the failing state is in {}",
                        self.plan.label,
                        sim.time(),
                        self.out.display(),
                        failed.display()
                    ))
                    .into());
                }
            };
            if let Err(e) = after_step(&info, sim, &mut self.recorder) {
                progress.finish_as(&format!("stopped ({})", one_line(&e.to_string())));
                return Err(e);
            }
            if let Some(dt) = self.plan.vtk_interval
                && sim.time() >= self.state.next_vtk - 1e-12
            {
                self.write_vtk(sim)?;
                while self.state.next_vtk <= sim.time() + 1e-12 {
                    self.state.next_vtk += dt;
                }
            }
            if let Some(dt) = self.plan.checkpoint_interval
                && sim.time() >= self.state.next_checkpoint - 1e-12
            {
                while self.state.next_checkpoint <= sim.time() + 1e-12 {
                    self.state.next_checkpoint += dt;
                }
                self.write_checkpoint(sim, driver)?;
            }
            progress.update(sim.steps(), sim.time());
        }
        self.recorder.flush()?;
        progress.finish_as("finished");
        let wall = start.elapsed().as_secs_f64();
        let steps = sim.steps() - steps_start;
        Ok(RunSummary {
            steps,
            wall_seconds: wall,
            particle_steps_per_second: n as f64 * steps as f64 / wall.max(1e-9),
        })
    }
}

/// True when a sampling instant k·interval lies in (t0, t1]: a step from t0 to t1
/// takes the sample of a series recorded every `interval` seconds.
pub fn crossed(t0: f64, t1: f64, interval: f64) -> bool {
    (t1 / interval + 1e-9).floor() > (t0 / interval + 1e-9).floor()
}

/// A message on one line, for the progress file.
fn one_line(message: &str) -> String {
    message.lines().collect::<Vec<_>>().join("; ")
}

/// What a run took.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Steps taken in this invocation.
    pub steps: u64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// Throughput.
    pub particle_steps_per_second: f64,
}
