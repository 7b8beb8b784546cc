//! End-to-end tests of `hydroelastic simulate`: a resumed run equals an uninterrupted
//! one byte for byte, an unstable run stops with a message and keeps its outputs, and
//! bad input names the key.
#![allow(clippy::needless_range_loop)]

use std::path::Path;
use std::process::Output;

mod common;

fn simulate(case: &Path, out: &Path, extra: &[&str]) -> Output {
    common::bin()
        .arg("simulate")
        .arg(case)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .args(extra)
        .output()
        .unwrap()
}

/// A coarse still tank with probes, VTK and checkpoints.
fn tank_case(duration: f64, extra_fluid: &str) -> String {
    format!(
        r#"
[fluid]
dx = 0.1
gravity = 1.0
{extra_fluid}

[run]
duration = {duration}
vtk_interval = 0.5
probe_interval = 0.1
checkpoint_interval = 0.5

[tank]
min = [0.0, 0.0, 0.0]
max = [2.0, 0.1, 1.1]
walls = ["-x", "+x", "-z"]

[[blocks]]
min = [0.0, 0.0, 0.0]
max = [2.0, 0.1, 0.9]

[[conditions]]
type = "periodic"
axis = "y"
min = 0.0
max = 0.1

[[pressure_probes]]
name = "mid"
at = [1.0, 0.05, 0.45]

[[surface_gauges]]
name = "centre"
at = [1.0, 0.05]
z_range = [0.5, 1.1]
"#
    )
}

#[test]
fn resumed_run_equals_uninterrupted_run_byte_for_byte() {
    let dir = common::temp_dir("sim", "resume");
    let full = dir.join("full.toml");
    std::fs::write(&full, tank_case(1.6, "")).unwrap();
    let o = simulate(&full, &dir.join("a"), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // stop early (the last checkpoint is at t = 1.0), then resume to the same end time
    let short = dir.join("short.toml");
    std::fs::write(&short, tank_case(1.2, "")).unwrap();
    let o = simulate(&short, &dir.join("b"), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = simulate(&full, &dir.join("b"), &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let said = String::from_utf8_lossy(&o.stdout);
    let resumed_at = common::resumed_at(&said, "full");
    assert!(
        (1.0..1.1).contains(&resumed_at),
        "resumed at t = {resumed_at}"
    );
    for f in [
        "probes.csv",
        "particles.pvd",
        "vtk/particles_00003.vtu",
        "checkpoint.bin",
    ] {
        let a = std::fs::read(dir.join("a").join(f)).unwrap();
        let b = std::fs::read(dir.join("b").join(f)).unwrap();
        assert!(
            a == b,
            "{f} differs between the uninterrupted and the resumed run"
        );
    }
    let probes = std::fs::read_to_string(dir.join("a/probes.csv")).unwrap();
    assert!(probes.starts_with("time,p_mid,eta_centre"));
    assert_eq!(probes.lines().count(), 1 + 16, "one row per 0.1 s");
}

#[test]
fn resume_with_other_output_columns_is_refused() {
    // a run stopped at its checkpoint, resumed from a case that adds a pressure probe:
    // the rows would not fit the header already written
    let dir = common::temp_dir("sim", "resume-columns");
    let short = dir.join("short.toml");
    std::fs::write(&short, tank_case(0.6, "")).unwrap();
    let o = simulate(&short, &dir.join("b"), &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let more = dir.join("more.toml");
    let probe = "\n[[pressure_probes]]\nname = \"deep\"\nat = [0.5, 0.05, 0.2]\n";
    std::fs::write(&more, tank_case(1.0, "") + probe).unwrap();
    let before = std::fs::read(dir.join("b/probes.csv")).unwrap();
    let o = simulate(&more, &dir.join("b"), &["--resume"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "resumed with other columns");
    for needle in ["probes.csv", "time,p_mid,eta_centre", "p_deep"] {
        assert!(err.contains(needle), "message lacks `{needle}`: {err}");
    }
    assert_eq!(
        std::fs::read(dir.join("b/probes.csv")).unwrap(),
        before,
        "the refused resume changed probes.csv"
    );
}

#[test]
fn resume_without_checkpoint_is_refused() {
    let dir = common::temp_dir("sim", "no-ck");
    let case = dir.join("c.toml");
    std::fs::write(&case, tank_case(0.2, "")).unwrap();
    let o = simulate(&case, &dir.join("empty"), &["--resume"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no checkpoint"));
}

#[test]
fn unstable_run_stops_with_where_and_when_and_keeps_outputs() {
    let dir = common::temp_dir("sim", "unstable");
    let case = dir.join("c.toml");
    // a fixed step 30 times the acoustic limit
    std::fs::write(&case, tank_case(2.0, "fixed_dt = 0.05")).unwrap();
    let out = dir.join("out");
    let o = simulate(&case, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "the run should have stopped");
    for needle in ["unstable", "at step", "t = ", "particle", "kept in"] {
        assert!(err.contains(needle), "message lacks `{needle}`: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.join("failed.vtu").exists());
    assert!(out.join("vtk/particles_00000.vtu").exists());
    // the progress file ends with the stop, after the last step it reported
    let progress = std::fs::read_to_string(out.join("progress.txt")).unwrap();
    assert!(
        progress.starts_with("stopped unstable (") && progress.contains(" at step "),
        "{progress}"
    );
    let probes = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    assert!(
        probes.lines().count() >= 2,
        "the probe rows written before the failure are kept"
    );
}

/// `HYDROELASTIC_GPU_ADAPTER` (what a parallel sweep sets for each job on a machine with
/// several GPUs) picks the GPU a run takes; a value that is not an index, or an index
/// past the machine's GPUs, is refused naming the variable, with `--backend auto` too
/// (no quiet fall-back to the CPU). With an adapter (lavapipe in CI, where
/// `HYDROELASTIC_REQUIRE_GPU` makes a missing one a failure) GPU 0 runs.
#[test]
fn the_gpu_a_run_takes_is_named_by_the_environment() {
    let dir = common::temp_dir("sim", "gpu-adapter");
    let case = dir.join("c.toml");
    std::fs::write(&case, tank_case(0.05, "")).unwrap();
    let run = |index: &str, backend: &str, out: &str| {
        common::bin()
            .arg("simulate")
            .arg(&case)
            .arg("--out")
            .arg(dir.join(out))
            .args(["--backend", backend])
            .env("HYDROELASTIC_GPU_ADAPTER", index)
            .output()
            .unwrap()
    };
    for (index, backend, said) in [
        (
            "x",
            "gpu",
            "HYDROELASTIC_GPU_ADAPTER: `x` is not the index of a GPU",
        ),
        (
            "99",
            "gpu",
            "HYDROELASTIC_GPU_ADAPTER: asks for GPU 99, but this machine has",
        ),
        (
            "99",
            "auto",
            "HYDROELASTIC_GPU_ADAPTER: asks for GPU 99, but this machine has",
        ),
    ] {
        let o = run(index, backend, "refused");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && e.contains(said),
            "{index}, {backend}: {e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    }
    if let Err(e) = fluid_sph::gpu::GpuContext::new() {
        if std::env::var_os("HYDROELASTIC_REQUIRE_GPU").is_some() {
            panic!("HYDROELASTIC_REQUIRE_GPU is set but there is no adapter: {e}");
        }
        eprintln!("skipped the run on GPU 0: no GPU adapter ({e})");
        return;
    }
    let o = run("0", "gpu", "first");
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && e.contains(": gpu: "), "{e}");
}

#[test]
fn bad_fluid_input_names_the_key() {
    let dir = common::temp_dir("sim", "bad");
    let cases = [
        ("unknown", tank_case(1.0, "viscosity = 0.1"), "viscosity"),
        (
            "dx",
            tank_case(1.0, "").replace("dx = 0.1", "dx = -0.1"),
            "fluid.dx",
        ),
        ("cfl", tank_case(1.0, "cfl = 3.0"), "fluid.cfl"),
        (
            "shifting",
            tank_case(1.0, "shifting = -2.0"),
            "fluid.shifting",
        ),
        (
            "shifting correction without shifting",
            tank_case(1.0, "shifting_correction = true"),
            "fluid.shifting_correction",
        ),
        (
            "face",
            tank_case(1.0, "").replace("\"-z\"]", "\"down\"]"),
            "tank.walls[2]",
        ),
        (
            "duration",
            tank_case(1.0, "").replace("duration = 1", "durationx = 1"),
            "durationx",
        ),
        (
            "periodic",
            tank_case(1.0, "").replace("max = 0.1\n", "max = -0.1\n"),
            "conditions[0]",
        ),
        (
            "diffusion",
            tank_case(1.0, "density_diffusion = \"marrone\""),
            "marrone",
        ),
    ];
    for (name, text, needle) in cases {
        let case = dir.join(format!("{name}.toml"));
        std::fs::write(&case, text).unwrap();
        let o = simulate(&case, &dir.join(name), &[]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{name}: accepted");
        assert!(
            err.contains(needle),
            "{name}: message does not name `{needle}`: {err}"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

/// The validations that build their own tank take `--set fluid.*` as a case's
/// `[fluid]` table: a value out of range is refused by the scheme's own check, which
/// names the key, before anything runs (dam break, standing wave, still water alike);
/// those of a built-in case refuse an unknown key of it as a case file's.
#[test]
fn validations_refuse_a_scheme_setting_out_of_range_naming_it() {
    for (validation, setting, key) in [
        (
            "dam-break",
            "fluid.h_coefficient=0.5",
            "fluid.h_coefficient",
        ),
        ("dam-break", "fluid.h_coefficient=3", "fluid.h_coefficient"),
        (
            "dam-break",
            "fluid.h_coefficient=nan",
            "fluid.h_coefficient",
        ),
        ("standing-wave", "fluid.alpha=-0.1", "fluid.alpha"),
        ("standing-wave", "fluid.alpha=nan", "fluid.alpha"),
        (
            "standing-wave",
            "fluid.h_coefficient=3",
            "fluid.h_coefficient",
        ),
        ("standing-wave", "fluid.shifting=-2", "fluid.shifting"),
        // the Taylor correction corrects shifted particles, so it needs shifting
        (
            "standing-wave",
            "fluid.shifting_correction=true",
            "fluid.shifting_correction",
        ),
        (
            "still-water",
            "fluid.density_diffusion=lots",
            "density_diffusion",
        ),
        // the validations of a built-in case change it as they would a case file
        ("heave-rectangle", "fluid.dxx=0.1", "dxx"),
        ("heave-decay", "coupled.durationn=1", "durationn"),
    ] {
        let err = common::refused(
            common::bin().args(["validate", validation, "--quiet", "--set", setting]),
            &format!("{validation} --set {setting}"),
        );
        assert!(
            err.contains(key)
                && err.contains(&format!("--set {}=", setting.split('=').next().unwrap())),
            "{validation} --set {setting}: {err}"
        );
    }
    // a key of another table is refused naming the command: it has no case file
    let err = common::refused(
        common::bin().args([
            "validate",
            "standing-wave",
            "--quiet",
            "--set",
            "radiation.amplitude=0.1",
        ]),
        "a radiation key",
    );
    assert!(err.contains("validate standing-wave"), "{err}");
}
