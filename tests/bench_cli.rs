//! End-to-end tests of `hydroelastic bench`: a small `large` dam break with particle
//! shifting runs and says so, and shifting options the scheme refuses are refused
//! naming the option.

mod common;

fn bench_large(extra: &[&str]) -> std::process::Output {
    common::bin()
        .args([
            "bench",
            "large",
            "--particles",
            "3000",
            "--steps",
            "3",
            "--backend",
            "cpu",
            "--threads",
            "1",
        ])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn bench_runs_with_particle_shifting_and_refuses_bad_shifting_options() {
    let out = bench_large(&["--shifting", "2", "--shifting-correction"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("particle shifting: A = 2 with its Taylor correction"),
        "{stdout}"
    );
    assert!(stdout.contains("particle-steps/s"), "{stdout}");
    // without shifting nothing is said of it
    let plain = bench_large(&[]);
    assert!(plain.status.success());
    assert!(!String::from_utf8_lossy(&plain.stdout).contains("particle shifting"));
    for (args, why) in [
        (&["--shifting-correction"][..], "needs fluid.shifting"),
        (&["--shifting", "20"][..], "(0, 10]"),
    ] {
        let out = bench_large(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} was accepted");
        assert!(
            stderr.contains("--shifting") && stderr.contains(why),
            "{args:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// `bench section` runs the default case in native 2-D and as the slab at the spacing
/// asked and prints both rows and their ratio; the neighbour counts show the two
/// spaces (about 47 within 2h = 4 dx in 2-D, five times that with the slab's images).
/// A spacing too coarse for the draft and a non-positive duration are refused.
#[test]
fn bench_section_times_native_2d_against_the_slab() {
    let out = common::bin()
        .args([
            "bench",
            "section",
            "--resolution",
            "4",
            "--duration",
            "0.05",
            "--threads",
            "1",
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let row = |space: &str| -> Vec<f64> {
        stdout
            .lines()
            .find(|l| l.trim_start().starts_with("T/4") && l.contains(space))
            .unwrap_or_else(|| panic!("no {space} row in {stdout}"))
            .split_whitespace()
            .filter_map(|v| v.parse().ok())
            .collect()
    };
    // particles, steps, wall, neighbours, wall per simulated second
    let (plane, slab) = (row("2-D"), row("slab"));
    assert_eq!(plane[0], slab[0], "the same particles: {stdout}");
    assert!(plane[3] > 30.0 && plane[3] < 60.0, "{stdout}");
    assert!(slab[3] > 3.0 * plane[3], "{stdout}");
    assert!(
        stdout.contains("T/4: the slab takes") && stdout.contains("times as long as native 2-D"),
        "{stdout}"
    );
    for bad in [["--resolution", "1"], ["--duration", "0"]] {
        let err = common::refused(
            common::bin().args(["bench", "section"]).args(bad),
            &bad.join(" "),
        );
        assert!(err.contains(bad[0]), "{err}");
    }
}
