//! `sweep --jobs N`: the jobs as child processes sharing the cores (and the GPUs), with their progress lines.

use super::*;

/// How `sweep` runs its pending jobs: how many at once (child processes), and how
/// often it reports their progress when there are several.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parallel {
    /// Jobs run at once.
    pub jobs: usize,
    /// Time between two reports of the running jobs' progress lines.
    pub report_every: std::time::Duration,
}

impl Parallel {
    /// One job at a time (in this process, with its own progress display).
    pub const SERIAL: Parallel = Parallel {
        jobs: 1,
        report_every: std::time::Duration::from_secs(60),
    };
}

/// A job of a parallel sweep, running as a child process.
pub(super) struct RunningJob {
    /// Its folder's name (`heave-w1.2000`, `rest-w1.2000`).
    name: String,
    /// Its folder.
    dir: PathBuf,
    /// The GPU it was given (an index for [`fluid_sph::gpu::ADAPTER_VARIABLE`]), where
    /// the machine has several.
    gpu: Option<usize>,
    child: std::process::Child,
    /// The threads copying its stdout and stderr to ours ([`forward_lines`]).
    output: Vec<std::thread::JoinHandle<()>>,
}

/// Copies a child job's output stream to ours line by line, each line after the job's
/// name in brackets, so that the lines of jobs running side by side (a resume line, an
/// error) say whose they are.
pub(super) fn forward_lines(
    name: &str,
    stream: impl std::io::Read + Send + 'static,
    to_stderr: bool,
) -> std::thread::JoinHandle<()> {
    let name = name.to_string();
    std::thread::spawn(move || {
        use std::io::BufRead;
        for line in std::io::BufReader::new(stream)
            .lines()
            .map_while(|l| l.ok())
        {
            if to_stderr {
                eprintln!("[{name}] {line}");
            } else {
                println!("[{name}] {line}");
            }
        }
    })
}

/// One line per running job, from the progress file each keeps in its folder:
/// "  heave-w1.2000: 34 %, step 1490 t = 8.912/26.200 s, 1.1e5 particle-steps/s, ETA 58 min".
pub(super) fn progress_report(running: &[RunningJob]) -> Vec<String> {
    running
        .iter()
        .map(|j| {
            let line = crate::progress::read_status(&j.dir).unwrap_or_else(|| "starting".into());
            format!("  {}: {line}", j.name)
        })
        .collect()
}

/// The GPU (of `gpus`) that the fewest of the running jobs were given, the first of
/// them on a tie: a parallel sweep puts one job on each GPU before a second on any.
pub(super) fn least_loaded_gpu(given: impl Iterator<Item = usize>, gpus: usize) -> usize {
    let mut load = vec![0usize; gpus];
    for g in given {
        if g < gpus {
            load[g] += 1;
        }
    }
    (0..gpus).min_by_key(|&g| load[g]).unwrap_or(0)
}

/// The GPUs a parallel sweep spreads its jobs over: their names, where the backend may
/// take a GPU, the machine has more than one, and the user has not named one with
/// [`fluid_sph::gpu::ADAPTER_VARIABLE`] (then every job takes that one). Empty
/// otherwise: the jobs take the adapter wgpu offers, as a single run does.
pub(super) fn gpus_to_spread_over(backend: fluid_sph::gpu::Backend) -> Vec<String> {
    if backend == fluid_sph::gpu::Backend::Cpu
        || std::env::var_os(fluid_sph::gpu::ADAPTER_VARIABLE).is_some()
    {
        return Vec::new();
    }
    let gpus: Vec<String> = fluid_sph::gpu::gpu_adapters()
        .iter()
        .map(|a| a.get_info().name)
        .collect();
    if gpus.len() > 1 { gpus } else { Vec::new() }
}

pub(super) fn run_parallel(
    case_path: &Path,
    out: &Path,
    pending: &[&Job],
    parallel: Parallel,
    rc: &RadiationCase,
    quiet: bool,
    rest: bool,
) -> Result<()> {
    let backend = rc.scheme.backend;
    let jobs = parallel.jobs;
    let exe = std::env::current_exe()?;
    let mut last_report = std::time::Instant::now();
    let threads = (std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        / jobs)
        .max(1);
    let gpus = gpus_to_spread_over(backend);
    let mut queue: Vec<&Job> = pending.to_vec();
    queue.reverse();
    let mut running: Vec<RunningJob> = Vec::new();
    // jobs that failed: no further job starts, the running ones finish
    let mut failed: Vec<String> = Vec::new();
    while (!queue.is_empty() && failed.is_empty()) || !running.is_empty() {
        while running.len() < jobs && failed.is_empty() {
            let Some(j) = queue.pop() else { break };
            let mut cmd = Command::new(&exe);
            cmd.arg("run")
                .arg(case_path)
                .args([
                    "--mode",
                    &j.mode,
                    "--omega",
                    &j.omega.to_string(),
                    "--threads",
                    &threads.to_string(),
                    "--quiet",
                    "--backend",
                    match backend {
                        fluid_sph::gpu::Backend::Cpu => "cpu",
                        fluid_sph::gpu::Backend::Gpu => "gpu",
                        fluid_sph::gpu::Backend::Auto => "auto",
                    },
                    "--out",
                ])
                .arg(out);
            let (folder, dir) = if rest {
                cmd.arg("--rest");
                (j.rest_folder(), out.join(j.rest_folder()))
            } else {
                (j.folder(), job_dir(out, j))
            };
            if dir.join(crate::runner::CHECKPOINT).exists() {
                cmd.arg("--resume");
            }
            for s in &rc.settings {
                cmd.arg("--set").arg(s);
            }
            if rc.force_memory {
                cmd.arg("--force");
            }
            let gpu = (!gpus.is_empty()).then(|| {
                let g = least_loaded_gpu(running.iter().filter_map(|r| r.gpu), gpus.len());
                cmd.env(fluid_sph::gpu::ADAPTER_VARIABLE, g.to_string());
                g
            });
            if !quiet {
                match gpu {
                    Some(g) => {
                        println!("started {folder} ({threads} threads, GPU {g}: {})", gpus[g])
                    }
                    None => println!("started {folder} ({threads} threads)"),
                }
            }
            // a progress file left by an earlier, interrupted try would be read as this one's
            let _ = std::fs::remove_file(dir.join(crate::progress::PROGRESS_FILE));
            let mut child = cmd
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()?;
            let mut output = Vec::new();
            if let Some(o) = child.stdout.take() {
                output.push(forward_lines(&folder, o, false));
            }
            if let Some(e) = child.stderr.take() {
                output.push(forward_lines(&folder, e, true));
            }
            running.push(RunningJob {
                name: folder,
                dir,
                gpu,
                child,
                output,
            });
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        if !quiet && last_report.elapsed() >= parallel.report_every {
            for line in progress_report(&running) {
                println!("{line}");
            }
            last_report = std::time::Instant::now();
        }
        let mut i = 0;
        while i < running.len() {
            if let Some(status) = running[i].child.try_wait()? {
                let job = running.remove(i);
                for t in job.output {
                    // a forwarding thread ends with its stream; one that panicked lost lines only
                    let _ = t.join();
                }
                if !status.success() {
                    eprintln!(
                        "job {} failed ({status}); no further job starts, and the {} still running go on to their end",
                        job.name,
                        running.len()
                    );
                    failed.push(format!("{} ({status})", job.name));
                } else if !quiet {
                    println!("finished {}", job.name);
                }
            } else {
                i += 1;
            }
        }
    }
    if !failed.is_empty() {
        bail!(
            "{} failed, {} not started; a failed job's folder keeps what it wrote (its message is above, after its name), and a rerun of the sweep resumes what was not finished",
            failed.join(", "),
            queue.len()
        );
    }
    Ok(())
}
