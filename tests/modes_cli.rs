//! End-to-end tests of `hydroelastic modes` through the built binary.
#![allow(clippy::needless_range_loop)]

mod common;

#[test]
fn barge_modes_json_matches_closed_form_and_writes_files() {
    let out = common::temp_dir("test", "modes-json");
    let o = common::bin()
        .args(["modes", "cases/barge.toml", "--json", "--out"])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    let modes = v["modes"].as_array().unwrap();
    let names: Vec<&str> = modes.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["heave", "pitch", "2VB", "3VB"]);
    // Closed-form uniform free-free: ω = (βL)² √(EI/(m L⁴)), βL from Thomson App. D.
    let (ei, m, l): (f64, f64, f64) = (8.3e11, 80001.25, 120.0);
    for (i, bl) in [(2, 4.7300407449f64), (3, 7.8532046241)] {
        let exact = bl * bl * (ei / (m * l.powi(4))).sqrt();
        let got = modes[i]["omega"].as_f64().unwrap();
        assert!(
            (got - exact).abs() < 1e-5 * exact,
            "{}: {got} vs {exact}",
            names[i]
        );
        assert_eq!(modes[i]["nodes"].as_array().unwrap().len(), i);
    }
    for md in modes {
        let err = md["fit"]["max_error_relative_to_bow"].as_f64().unwrap();
        assert!(err < 1e-3, "{}: fit error {err}", md["name"]);
        assert_eq!(
            md["fit"]["coefficients_x_metres"].as_array().unwrap().len(),
            10
        );
    }
    // heave–heave restoring ρ g B L
    let c00 = v["restoring_matrix"][0][0].as_f64().unwrap();
    assert!((c00 - 1025.0 * 9.81 * 14.0 * 120.0).abs() < 1e-6 * c00);
    for f in ["modes.csv", "modes.json", "modes.png", "modes.svg"] {
        let p = out.join(f);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{f} missing"
        );
    }
    let csv = std::fs::read_to_string(out.join("modes.csv")).unwrap();
    assert!(csv.starts_with("x,heave,pitch,2VB,3VB"));
    assert_eq!(csv.lines().count(), 242);
}

fn run_case(name: &str, text: &str) -> (bool, String) {
    let dir = common::temp_dir("test", name);
    let p = dir.join("case.toml");
    std::fs::write(&p, text).unwrap();
    let o = common::bin()
        .args(["modes"])
        .arg(&p)
        .arg("--out")
        .arg(dir.join("out"))
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

const HULL: &str = "[hull]\nlength = 120.0\nbreadth = 14.0\ndepth = 11.15\ndraft = 5.575\n";

#[test]
fn bad_input_is_reported_with_the_key_and_never_panics() {
    let cases = [
        ("unknown-key", format!("{HULL}[beam]\nbending_stiffness = 1e11\nmass_per_length = 8e4\nstiffnes = 3\n"), "stiffnes"),
        ("missing-key", format!("{HULL}[beam]\nbending_stiffness = 1e11\n"), "mass_per_length"),
        ("negative-ei", format!("{HULL}[beam]\nbending_stiffness = -1e11\nmass_per_length = 8e4\n"), "beam.bending_stiffness"),
        ("zero-mass", format!("{HULL}[beam]\nbending_stiffness = 1e11\nmass_per_length = 0\n"), "beam.mass_per_length"),
        ("one-element", format!("{HULL}[beam]\nelements = 1\nbending_stiffness = 1e11\nmass_per_length = 8e4\n"), "beam.elements"),
        ("table-order", format!("{HULL}[beam]\nbending_stiffness = {{ x = [0, 80, 40, 120], values = [1, 1, 1, 1] }}\nmass_per_length = 8e4\n"), "increase"),
        ("table-outside", format!("{HULL}[beam]\nbending_stiffness = {{ x = [0, 130], values = [1, 1], interpolation = \"steps\" }}\nmass_per_length = 8e4\n"), "outside"),
        ("no-beam", HULL.to_string(), "[beam]"),
        ("negative-length", "[hull]\nlength = -1.0\nbreadth = 14.0\ndepth = 11.15\ndraft = 5.575\n[beam]\nbending_stiffness = 1e11\nmass_per_length = 8e4\n".to_string(), "hull.length"),
        ("bad-ends", format!("{HULL}[beam]\nends = \"free-floating\"\nbending_stiffness = 1e11\nmass_per_length = 8e4\n"), "floating"),
    ];
    for (name, text, needle) in cases {
        let (ok, err) = run_case(name, &text);
        assert!(!ok, "{name}: accepted");
        assert!(
            err.contains(needle),
            "{name}: message does not name `{needle}`: {err}"
        );
        assert!(!err.contains("panicked"), "{name}: panicked: {err}");
    }
}
