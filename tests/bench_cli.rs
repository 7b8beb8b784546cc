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
