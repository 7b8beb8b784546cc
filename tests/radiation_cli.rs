//! End-to-end tests of the main job: `hydroelastic sweep` on its built-in default (the
//! coarse heaving rectangle) writes the coefficient table, the WAMIT export and plots,
//! agrees with potential flow within the loose bounds of its resolution, and a second
//! sweep does not repeat the finished job; `check` prints the derived parameters and
//! refuses inconsistent cases naming the key.

use std::path::PathBuf;
use std::process::Output;

mod common;

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn the_built_in_default_sweep_completes_and_compares_with_potential_flow() {
    let _slot = common::solver_slot();
    let out = common::temp_dir("rad", "default");
    ok(&common::bin()
        .args(["sweep", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap());
    let csv = std::fs::read_to_string(out.join("coefficients.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "mode_r,mode_s,omega,added_mass,damping,added_mass_spread,damping_spread,past_reflections"
    );
    // one mode, so no pair to check: the symmetry and reciprocity table is its header
    assert_eq!(
        std::fs::read_to_string(out.join("pair_checks.csv"))
            .unwrap()
            .trim(),
        "omega,mode_r,mode_s,check,added_mass,damping,added_mass_spread,damping_spread,\
         added_mass_of_diagonals,damping_of_diagonals,criterion,met"
    );
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&row[..2], &["heave", "heave"]);
    // the default's window closes before the reflections are back
    assert_eq!(row[7], "false", "{row:?}");
    let a: f64 = row[3].parse().unwrap();
    let b: f64 = row[4].parse().unwrap();
    // potential flow at ω' = 0.8 (shared/reference/README.md §4): a' = 0.825, b' = 0.213
    // with ρBT = 2000 kg/m and √(B/2g) = 0.3193 s
    let (a_ref, b_ref) = (0.825 * 2000.0, 0.213 * 2000.0 / (2.0f64 / 19.62).sqrt());
    // Bounds for 4 particles across the draft (mDBC, h = 2 dx, shifting): the added mass
    // within 20 %; the force-based damping comes out 1.3-1.8 times too high at this
    // spacing (docs/notes/2026-12-25-native-2d.md), so it is bounded to a factor 2.5; the damping
    // from the radiated wave half a wavelength out, within 30 % (one wavelength out the
    // wave has not yet fully arrived when the steady window opens).
    assert!(
        (a / a_ref - 1.0).abs() < 0.2,
        "A = {a}, potential flow {a_ref}"
    );
    assert!(
        b > 0.0 && b < 2.5 * b_ref,
        "B = {b}, potential flow {b_ref}"
    );
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("heave-w2.5057/result.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(report["waves"][0]["wavelengths"].as_f64(), Some(0.5));
    let bw = report["waves"][0]["damping_from_waves"].as_f64().unwrap();
    assert!(
        (bw / b_ref - 1.0).abs() < 0.3,
        "B from waves = {bw}, potential flow {b_ref}"
    );
    // the body's mean power over the steady window is the damping's, ½ B ω² q_a²; the
    // case has no artificial viscosity (α = 0, shifting) and no laminar term
    let e = &report["energy"];
    let omega: f64 = row[2].parse().unwrap();
    let power = e["body_power"].as_f64().unwrap();
    let from_b = 0.5 * b * omega * omega * 0.1 * 0.1;
    assert!(
        (power / from_b - 1.0).abs() < 0.05,
        "body power {power} W, ½ B ω² q_a² = {from_b} W"
    );
    assert_eq!(e["artificial_viscosity"].as_f64(), Some(0.0), "{e}");
    assert_eq!(e["laminar_viscosity"].as_f64(), Some(0.0));
    // the budget by region: four regions, the diffusion's motion part a loss near the
    // hull, and the hydrostatic part of the diffusion's power given
    let regions = e["regions"].as_array().unwrap();
    assert_eq!(regions.len(), 4, "{e}");
    assert!(regions[0][1].as_f64().unwrap() > 0.0, "{e}");
    assert!(
        e["density_diffusion_hydrostatic"]
            .as_f64()
            .unwrap()
            .is_finite()
    );
    assert!(e["density_diffusion"].as_f64().unwrap().is_finite());
    let energy_csv = std::fs::read_to_string(out.join("heave-w2.5057/energy.csv")).unwrap();
    assert!(
        energy_csv.starts_with("time,kinetic,potential,elastic,"),
        "{energy_csv}"
    );
    // windows.csv holds the one-period windows whose mean coefficients.csv reports,
    // inside the steady window the report gives
    let windows = std::fs::read_to_string(out.join("heave-w2.5057/windows.csv")).unwrap();
    let mut wl = windows.lines();
    assert_eq!(
        wl.next().unwrap(),
        "mode_r,mode_s,omega,window_start,window_end,added_mass,damping"
    );
    let rows: Vec<Vec<f64>> = wl
        .map(|l| l.split(',').skip(2).map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(
        rows.len() as u64,
        report["result"]["windows"].as_u64().unwrap()
    );
    let interval = &report["result"]["window"];
    let (w0, w1) = (interval[0].as_f64().unwrap(), interval[1].as_f64().unwrap());
    assert!(rows.iter().all(|r| r[1] >= w0 - 1e-9 && r[2] <= w1 + 1e-9));
    let mean_b = rows.iter().map(|r| r[4]).sum::<f64>() / rows.len() as f64;
    assert!(
        (mean_b / b - 1.0).abs() < 1e-9,
        "windows' mean B {mean_b}, B {b}"
    );
    // the table beside the case's reference (the rectangle's potential flow, whose ω'
    // = 0.8 is printed 2.505674 rad/s against the case's 2.5057)
    let comparison = std::fs::read_to_string(out.join("reference_comparison.csv")).unwrap();
    let mut cl = comparison.lines();
    assert_eq!(
        cl.next().unwrap(),
        "omega,mode_r,mode_s,added_mass,reference_added_mass,added_mass_ratio,\
         added_mass_error,damping,reference_damping,damping_ratio,damping_error"
    );
    let c: Vec<&str> = cl.next().unwrap().split(',').collect();
    assert_eq!(&c[1..3], &["heave", "heave"]);
    let field = |i: usize| c[i].parse::<f64>().unwrap();
    assert_eq!(field(3), a);
    assert_eq!(field(4), 1650.0);
    assert!((field(5) - a / 1650.0).abs() < 1e-12, "{c:?}");
    assert!((field(6) - (a - 1650.0) / 1650.0).abs() < 1e-12, "{c:?}");
    assert_eq!(field(8), 1334.2712);
    assert!((field(9) - b / 1334.2712).abs() < 1e-12, "{c:?}");
    assert_eq!(cl.next(), None);
    assert!(out.join("coefficients.1").exists());
    assert!(out.join("plots/B_heave_heave.png").exists());
    assert!(out.join("plots/summary.png").exists() && out.join("plots/summary.svg").exists());
    dataset_reads_back_in_xarray(&out);
    a_capytaine_layout_dataset_is_a_reference(&out);
    assert!(out.join("heave-w2.5057/forces.csv").exists());
    // a second sweep reads the finished job back instead of running it
    let second = ok(&common::bin()
        .args(["sweep", "--out"])
        .arg(&out)
        .output()
        .unwrap());
    assert!(second.contains("0 to run"), "{second}");
    assert!(
        second.contains("A_heave,heave = ") && second.contains("against the reference's 1.650e3"),
        "{second}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("coefficients.csv")).unwrap(),
        csv
    );
    // `run` of the same job from the case file reads it back and sets it beside the
    // reference too
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let one = ok(&common::bin()
        .args(["run", "--mode", "heave", "--omega", "2.5057"])
        .arg(root.join("cases/default.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap());
    assert!(
        one.contains("finished before") && one.contains("against the reference's 1.650e3"),
        "{one}"
    );
    // the same case as a quasi-2-D periodic slab (same scheme, same dx): its added
    // mass and force damping within the two runs' window spreads of the native 2-D
    // run's
    let text = std::fs::read_to_string(root.join("cases/default.toml")).unwrap();
    let slab_text = common::with_shipped_reference(&text.replace(
        "boundary = \"mdbc\"\n",
        "boundary = \"mdbc\"\ndimensions = 3\n",
    ));
    assert!(slab_text.contains("dimensions = 3"), "{slab_text}");
    let slab_dir = common::temp_dir("rad", "default-slab");
    let slab_case = slab_dir.join("default-slab.toml");
    std::fs::write(&slab_case, slab_text).unwrap();
    let slab_said = ok(&common::bin()
        .args(["run", "--quiet", "--mode", "heave", "--omega", "2.5057"])
        .arg(&slab_case)
        .arg("--out")
        .arg(&*slab_dir)
        .output()
        .unwrap());
    let slab: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(slab_dir.join("heave-w2.5057/result.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        slab["scheme"]["dimensions"].as_u64(),
        Some(3),
        "{slab_said}"
    );
    assert_eq!(report["scheme"]["dimensions"].as_u64(), Some(2));
    let coefficient =
        |r: &serde_json::Value, key: &str| r["result"]["coefficients"][0][key].as_f64().unwrap();
    for (value, spread) in [
        ("added_mass", "added_mass_spread"),
        ("damping", "damping_spread"),
    ] {
        let (plane, flat_spread) = (coefficient(&report, value), coefficient(&report, spread));
        let (slabbed, slab_spread) = (coefficient(&slab, value), coefficient(&slab, spread));
        println!(
            "{value}: native 2-D {plane:.1} ± {flat_spread:.1}, slab {slabbed:.1} ± {slab_spread:.1}"
        );
        assert!(
            (plane - slabbed).abs() < flat_spread + slab_spread,
            "{value}: native 2-D {plane} ± {flat_spread}, slab {slabbed} ± {slab_spread}"
        );
    }
}

/// xarray opens the sweep's `coefficients.nc` and finds at (omega, radiating_dof,
/// influenced_dof) every value of `coefficients.csv`, bit for bit, with ρ, g, the depth
/// and the index convention.
fn dataset_reads_back_in_xarray(out: &std::path::Path) {
    let said = common::python(
        r#"
import sys, xarray as xr
ds = xr.open_dataset(sys.argv[1])
for w in ds.omega.values:
    for r in ds.radiating_dof.values:
        for s in ds.influenced_dof.values:
            x = ds.sel(omega=w, radiating_dof=r, influenced_dof=s)
            v = [float(w), float(x.added_mass), float(x.radiation_damping),
                 float(x.added_mass_spread), float(x.radiation_damping_spread)]
            print(",".join([str(r), str(s)] + [repr(f) for f in v]))
print(f"rho={float(ds.rho)!r} g={float(ds.g)!r} depth={float(ds.water_depth)!r}",
      ds.attrs["convention"][:51])
"#,
        &[out.join("coefficients.nc").as_os_str()],
    );
    let rows = coupling::table::read_csv(&out.join("coefficients.csv")).unwrap();
    let mut lines: Vec<&str> = said.lines().collect();
    let last = lines.pop().unwrap();
    assert_eq!(
        last, "rho=1000.0 g=9.81 depth=5.0 added_mass[omega, radiating_dof, influenced_dof] is",
        "{said}"
    );
    assert_eq!(lines.len(), rows.len(), "{said}");
    for r in &rows {
        let want = format!(
            "{},{},{:?},{:?},{:?},{:?},{:?}",
            r.mode_r,
            r.mode_s,
            r.omega,
            r.added_mass,
            r.damping,
            r.added_mass_spread,
            r.damping_spread
        );
        assert!(lines.contains(&want.as_str()), "{want} not in\n{said}");
    }
}

/// A dataset laid out as Capytaine writes it (its dimensions `[omega, influenced_dof,
/// radiating_dof]`, its rigid dof `Heave`, its scalar coordinates, NetCDF-3), holding the
/// rectangle's potential flow, as the default case's `[reference] netcdf`: `run` of the
/// finished job sets it beside that reference, and `check` refuses one computed for
/// another water density, naming the key.
fn a_capytaine_layout_dataset_is_a_reference(out: &std::path::Path) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let table =
        coupling::table::read_csv(&root.join("cases/reference/heave-rectangle-bt2.csv")).unwrap();
    let column = |f: fn(&coupling::Coefficient) -> f64| {
        table
            .iter()
            .map(|r| format!("{:?}", f(r)))
            .collect::<Vec<_>>()
            .join(",")
    };
    let write = |path: &std::path::Path, rho: &str| {
        common::python(
            r#"
import sys, numpy as np, xarray as xr
w, a, b = (np.array([float(v) for v in x.split(",")]) for x in sys.argv[2:5])
cube = ("omega", "influenced_dof", "radiating_dof")
ds = xr.Dataset(
    {"added_mass": (cube, a[:, None, None]), "radiation_damping": (cube, b[:, None, None])},
    coords={"omega": w, "period": ("omega", 2 * np.pi / w), "wavenumber": ("omega", w**2 / 9.81),
            "radiating_dof": ["Heave"], "influenced_dof": ["Heave"], "rho": float(sys.argv[5]),
            "g": 9.81, "water_depth": np.inf, "forward_speed": 0.0})
ds.attrs["capytaine_version"] = "3.0.0"
ds.to_netcdf(sys.argv[1], format="NETCDF3_64BIT")
"#,
            &[
                path.as_os_str(),
                column(|r| r.omega).as_ref(),
                column(|r| r.added_mass).as_ref(),
                column(|r| r.damping).as_ref(),
                rho.as_ref(),
            ],
        );
    };
    let text = std::fs::read_to_string(root.join("cases/default.toml")).unwrap();
    let case_with = |nc: &std::path::Path, name: &str| {
        let from = "csv = \"reference/heave-rectangle-bt2.csv\"";
        assert!(text.contains(from));
        let case = out.join(name);
        let reference = format!("netcdf = \"{}\"", nc.display());
        std::fs::write(&case, text.replace(from, &reference)).unwrap();
        case
    };
    let nc = out.join("capytaine-layout.nc");
    write(&nc, "1000.0");
    let case = case_with(&nc, "capytaine-reference.toml");
    let said = ok(&common::bin()
        .args(["run", "--mode", "heave", "--omega", "2.5057"])
        .arg(&case)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap());
    assert!(
        said.contains("finished before") && said.contains("against the reference's 1.650e3"),
        "{said}"
    );
    let checked = ok(&common::bin().arg("check").arg(&case).output().unwrap());
    assert!(
        checked.contains(&format!("reference {}: {} rows", nc.display(), table.len())),
        "{checked}"
    );
    let salty = out.join("capytaine-layout-1025.nc");
    write(&salty, "1025.0");
    let err = common::refused(
        common::bin()
            .arg("check")
            .arg(case_with(&salty, "capytaine-1025.toml")),
        "a dataset for rho = 1025",
    );
    assert!(
        err.contains("water.density = 1025") && err.contains("reference.netcdf"),
        "{err}"
    );
}

/// The dataset Capytaine 3.0 itself saved for the quick barge's four dry modes in deep
/// water (`scripts/bem_reference.py --netcdf`, coarse panels: a test file, not a
/// reference) reads to the table the same run printed, and `check` of the quick barge
/// accepts it as `[reference] netcdf`.
#[test]
fn a_dataset_capytaine_saved_reads_as_the_table_it_printed() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let data = root.join("tests/data");
    let names: Vec<String> = ["heave", "pitch", "2VB", "3VB"].map(String::from).to_vec();
    let modes = coupling::wamit::wamit_modes(&names, 1.0 / 60.0);
    let read = coupling::dataset::read_netcdf(&data.join("barge-quick-capytaine-deep.nc"), &modes)
        .unwrap();
    assert_eq!(read.density, Some(1025.0));
    assert_eq!(
        read.depth,
        coupling::dataset::DatasetDepth::Uniform(f64::INFINITY)
    );
    let printed = coupling::table::read_csv(&data.join("barge-quick-capytaine-deep.csv")).unwrap();
    assert_eq!(read.rows.len(), printed.len());
    assert_eq!(printed.len(), 2 * 16);
    for p in &printed {
        let r = read
            .rows
            .iter()
            .find(|r| r.mode_r == p.mode_r && r.mode_s == p.mode_s && r.omega == p.omega)
            .unwrap_or_else(|| panic!("{p:?} not read"));
        // the table prints six digits
        for (x, y) in [(r.added_mass, p.added_mass), (r.damping, p.damping)] {
            assert!(
                (x - y).abs() <= 1e-6 * y.abs() + 1e-12,
                "{r:?} against {p:?}"
            );
        }
    }
    let text = std::fs::read_to_string(root.join("cases/barge-quick.toml")).unwrap();
    let from = "csv = \"reference/barge-15m-bem.csv\"";
    assert!(text.contains(from));
    let dir = common::temp_dir("rad", "capytaine-barge");
    let case = dir.join("barge-quick-capytaine.toml");
    let nc = data.join("barge-quick-capytaine-deep.nc");
    std::fs::write(
        &case,
        text.replace(from, &format!("netcdf = \"{}\"", nc.display())),
    )
    .unwrap();
    let said = ok(&common::bin().arg("check").arg(&case).output().unwrap());
    assert!(
        said.contains(&format!("reference {}: 32 rows", nc.display())),
        "{said}"
    );
}

/// `radiation.rest_run`: the sweep first runs the tank with the body at rest, once,
/// into `rest-w<omega>`, and the forced job's analysis subtracts it; `run --rest` runs
/// only that (refused where the case does not ask for it) and does not repeat it.
#[test]
fn a_sweep_with_a_rest_run_subtracts_the_body_at_rest() {
    let _slot = common::solver_slot();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("cases/default.toml")).unwrap();
    // (its reference table is read relative to the case file); plain DBC at h = 1.3 dx
    // with 2 layers, three times as fast as the default's mDBC: this test is about the
    // rest run's bookkeeping
    let fast = common::with_plain_dbc(&text);
    // and short: a one-period ramp, half a period of transient, two periods analysed,
    // in a tank with one wavelength of wave zone (the damping zone stays one wavelength)
    let base = fast
        .split("[reference]")
        .next()
        .unwrap()
        .replace(
            "periods = 8\n",
            "periods = 3.5\nramp_periods = 1.0\ntransient_periods = 0.5\n",
        )
        .replace("wave_zone_wavelengths = 2.0", "wave_zone_wavelengths = 1.0");
    for changed in ["periods = 3.5", "wave_zone_wavelengths = 1.0"] {
        assert!(base.contains(changed), "{changed} not set in\n{base}");
    }
    let dir = common::temp_dir("rad", "rest-run");
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, &base).unwrap();
    let out = common::bin()
        .args([
            "run", "--mode", "heave", "--omega", "2.5057", "--rest", "--quiet",
        ])
        .arg(&plain)
        .arg("--out")
        .arg(dir.join("plain"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && e.contains("radiation.rest_run"),
        "{e}"
    );
    let case = dir.join("rest.toml");
    // and the phase-averaged flow, 8 phases a period
    let text = base
        .replace("periods = 3.5\n", "periods = 3.5\nrest_run = true\n")
        .replace(
            "[radiation.tank]",
            "[radiation.phase_average]\nphases = 8\n\n[radiation.tank]",
        );
    assert!(text.contains("[radiation.phase_average]"));
    std::fs::write(&case, text).unwrap();
    let s = ok(&common::bin().arg("check").arg(&case).output().unwrap());
    assert!(
        s.contains(
            "phase average: 8 phases, 24 × 29 nodes 0.1250 m apart, about 2 samples a phase"
        ),
        "{s}"
    );
    let out = dir.join("out");
    ok(&common::bin()
        .args(["sweep", "--quiet"])
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap());
    let rest = out.join("rest-w2.5057");
    assert!(rest.join("rest.done").exists());
    let rest_csv = std::fs::read_to_string(rest.join("forces.csv")).unwrap();
    let rows: Vec<Vec<f64>> = rest_csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // the body never moved, and the run lasted as long as the forced one
    assert!(rows.iter().all(|r| r[1] == 0.0 && r[2] == 0.0));
    let forced_csv = std::fs::read_to_string(out.join("heave-w2.5057/forces.csv")).unwrap();
    let last = |csv: &str| -> f64 {
        csv.lines()
            .last()
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(
        (last(&rest_csv) - last(&forced_csv)).abs() < 0.01,
        "rest and forced runs end apart"
    );
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("heave-w2.5057/result.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(report["rest_run"].as_str(), Some("rest-w2.5057"));
    // the energy budget has the rest run's powers over its window: the artificial
    // viscosity of the rest run's energy.csv there, not the forced run's
    let (energy, at_rest) = (&report["energy"], &report["energy"]["body_at_rest"]);
    let power = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    // the budget's window: the steady window's whole periods, here from the end of
    // the transient (1.5 periods) to the end of the run (3.5)
    let period = 2.0 * std::f64::consts::PI / 2.5057;
    let (t0, t1) = (1.5 * period, 3.5 * period + 1e-6);
    let rest_energy = std::fs::read_to_string(rest.join("energy.csv")).unwrap();
    let inside: Vec<f64> = rest_energy
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap())
                .collect::<Vec<f64>>()
        })
        .filter(|r| r[0] >= t0 && r[0] <= t1)
        .map(|r| r[4])
        .collect();
    let mean = inside.iter().sum::<f64>() / inside.len() as f64;
    let alpha = power(at_rest, "artificial_viscosity");
    assert!(
        (alpha - mean).abs() < 0.02 * mean.abs()
            && alpha != power(energy, "artificial_viscosity")
            && power(at_rest, "density_diffusion").is_finite()
            && power(at_rest, "wall_compression").is_finite(),
        "{energy}: the rest run's α over {t0}-{t1} s {mean}"
    );
    let a = report["result"]["coefficients"][0]["added_mass"]
        .as_f64()
        .unwrap();
    let b = report["result"]["coefficients"][0]["damping"]
        .as_f64()
        .unwrap();
    // DBC at h = 1.3 dx: the added mass within 50 % (potential flow 1,650 kg/m)
    assert!(
        (a / 1650.0 - 1.0).abs() < 0.5 && b > 0.0,
        "A = {a}, B = {b}"
    );
    phase_average_follows_the_motion(&out.join("heave-w2.5057"), 2.5057 * 0.1);
    // asked again, the rest run is read back, not repeated
    let stamp = std::fs::metadata(rest.join("forces.csv"))
        .unwrap()
        .modified()
        .unwrap();
    ok(&common::bin()
        .args([
            "run", "--mode", "heave", "--omega", "2.5057", "--rest", "--quiet",
        ])
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap());
    assert_eq!(
        std::fs::metadata(rest.join("forces.csv"))
            .unwrap()
            .modified()
            .unwrap(),
        stamp
    );
    truncated_markers_run_again(&case, &out);
    reanalyse_finished_jobs(&case, &out);
}

/// A finished marker cut short (a job killed while writing it, as before markers were
/// written atomically) is named, moved aside and its run done again from its checkpoint:
/// by the next sweep for a job's `result.json`, by `run --rest` for `rest.done`. The
/// coefficients and the rest run's forces come out as before.
fn truncated_markers_run_again(case: &std::path::Path, out: &std::path::Path) {
    let table = || std::fs::read_to_string(out.join("coefficients.csv")).unwrap();
    let rest_forces = || std::fs::read_to_string(out.join("rest-w2.5057/forces.csv")).unwrap();
    let (coefficients, forces) = (table(), rest_forces());
    let sweep = || {
        common::bin()
            .args(["sweep", "--quiet"])
            .arg(case)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let rest = || {
        common::bin()
            .args([
                "run", "--mode", "heave", "--omega", "2.5057", "--rest", "--quiet",
            ])
            .arg(case)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    for (marker, again) in [
        ("heave-w2.5057/result.json", &sweep as &dyn Fn() -> Output),
        ("rest-w2.5057/rest.done", &rest),
    ] {
        let path = out.join(marker);
        let whole = std::fs::read(&path).unwrap();
        std::fs::write(&path, &whole[..whole.len() / 2]).unwrap();
        let o = again();
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        ok(&o);
        assert!(
            e.contains(&path.display().to_string())
                && e.contains("does not read")
                && e.contains("runs again"),
            "{marker}: {e}"
        );
        let broken = out.join(format!("{marker}.broken"));
        assert_eq!(std::fs::read(&broken).unwrap().len(), whole.len() / 2);
        assert!(path.exists(), "{marker} was not written again");
        assert_eq!(table(), coefficients, "{marker}");
        assert_eq!(rest_forces(), forces, "{marker}");
        std::fs::remove_file(broken).unwrap();
    }
}

/// The phase average of a heaving section's job in `dir` (8 phases): a vorticity map
/// per phase and of its steady part and first harmonic, and under the keel's middle the water moves with the hull, w ≈ ω q_a
/// cos φ (`peak` = ω q_a), up at phase 0 and down at phase 4, at rest at 2 and 6.
fn phase_average_follows_the_motion(dir: &std::path::Path, peak: f64) {
    let maps = (0..8).map(|k| format!("vorticity_{k}.png")).chain([
        "vorticity_steady.png".into(),
        "vorticity_first_harmonic.png".into(),
    ]);
    for name in maps {
        let map = dir.join("phase_average").join(name);
        assert!(
            std::fs::metadata(&map).is_ok_and(|m| m.len() > 1000),
            "{}",
            map.display()
        );
    }
    let text = std::fs::read_to_string(dir.join("phase_average.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("phase,phase_deg,x,z,u,w,vorticity,samples")
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let num = |s: &str| s.parse::<f64>().ok();
    // the node nearest a quarter breadth out and 0.125 m under the keel (z = 4 m)
    let w_under = |phase: usize| -> f64 {
        rows.iter()
            .filter(|r| r[0] == phase.to_string())
            .filter_map(|r| {
                let (x, z, w) = (num(&r[2])?, num(&r[3])?, num(&r[5])?);
                Some(((x - 0.5).abs() + (z - 3.875).abs(), w))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, w)| w)
            .unwrap_or_else(|| panic!("no node under the keel at phase {phase}"))
    };
    let w: Vec<f64> = (0..8).map(w_under).collect();
    assert!(
        w[0] > 0.6 * peak
            && w[4] < -0.6 * peak
            && w[2].abs() < 0.3 * peak
            && w[6].abs() < 0.3 * peak,
        "w under the keel by phase {w:?} against ω q_a = {peak}"
    );
    // every phase was sampled, and some nodes carry a vorticity
    assert!(rows.iter().all(|r| num(&r[7]).is_some_and(|n| n >= 1.0)));
    assert!(rows.iter().any(|r| num(&r[6]).is_some_and(f64::is_finite)));
}

/// `sweep --reanalyse` on the finished sweep of `case` in `out` (a case with a rest
/// run): a result written by an older analysis is flagged and read back as it stands by
/// a plain sweep, and recomputed from the job's force history, without simulating, by
/// `--reanalyse`, which refuses a case that no longer lays the job out as it ran.
fn reanalyse_finished_jobs(case: &std::path::Path, out: &std::path::Path) {
    let sweep = |extra: &[&str], case: &std::path::Path| {
        common::bin()
            .args(["sweep", "--quiet"])
            .args(extra)
            .arg(case)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let table = || std::fs::read_to_string(out.join("coefficients.csv")).unwrap();
    let added_mass = |csv: &str| -> f64 {
        let row = csv.lines().nth(1).unwrap();
        row.split(',').nth(3).unwrap().parse().unwrap()
    };
    let analysed = table();
    let a = added_mass(&analysed);
    let job = out.join("heave-w2.5057");
    let stamp = |f: &str| std::fs::metadata(job.join(f)).unwrap().modified().unwrap();
    let forces_written = stamp("forces.csv");
    // an older analysis's result: no revision recorded, another added mass
    let path = job.join("result.json");
    let mut report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert!(report["analysis"].as_u64().unwrap() >= 1, "{report}");
    report.as_object_mut().unwrap().remove("analysis");
    report["result"]["coefficients"][0]["added_mass"] = serde_json::json!(2.0 * a);
    std::fs::write(&path, report.to_string()).unwrap();
    let plain = sweep(&[], case);
    let warning = String::from_utf8_lossy(&plain.stderr).into_owned();
    ok(&plain);
    assert!(
        warning.contains("older revision") && warning.contains("heave-w2.5057"),
        "{warning}"
    );
    assert_eq!(added_mass(&table()), 2.0 * a);
    // a job from before energy.csv was written is analysed without its energy budget
    std::fs::remove_file(job.join("energy.csv")).unwrap();
    let again = sweep(&["--reanalyse"], case);
    let e = String::from_utf8_lossy(&again.stderr).into_owned();
    ok(&again);
    assert!(!e.contains("older revision"), "{e}");
    assert_eq!(table(), analysed);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert!(report["energy"].is_null(), "{}", report["energy"]);
    assert_eq!(
        stamp("forces.csv"),
        forces_written,
        "the job was simulated again"
    );
    let text = std::fs::read_to_string(case).unwrap();
    // a second frequency not yet run is left out, not simulated
    let two = text.replace("frequencies = [2.5057]", "frequencies = [2.5057, 3.1321]");
    assert_ne!(two, text);
    let other = out.join("two.toml");
    std::fs::write(&other, two).unwrap();
    let partial = sweep(&["--reanalyse"], &other);
    let e = String::from_utf8_lossy(&partial.stderr).into_owned();
    ok(&partial);
    assert!(
        e.contains("not finished") && e.contains("heave-w3.1321"),
        "{e}"
    );
    assert!(!out.join("heave-w3.1321").exists() && !out.join("rest-w3.1321").exists());
    assert_eq!(table(), analysed);
    // the same job in a deeper tank is not the job that ran
    let deeper = text.replace(
        "[radiation.tank]\ndepth = 5.0",
        "[radiation.tank]\ndepth = 6.0",
    );
    assert_ne!(deeper, text);
    let other = out.join("deeper.toml");
    std::fs::write(&other, deeper).unwrap();
    let refused = sweep(&["--reanalyse"], &other);
    let e = String::from_utf8_lossy(&refused.stderr).into_owned();
    assert!(
        !refused.status.success() && e.contains("heave-w2.5057") && e.contains("tank.depth = 5"),
        "{e}"
    );
    assert_eq!(table(), analysed);
    finished_jobs_are_not_run_again(case, out, &other);
}

/// A finished job of `case` in `out` is read back by `run`, and neither `run` nor a
/// plain sweep takes it, nor `run --rest` its rest run, for the job of a case that
/// changed its tank (`deeper`), its scheme or its hull, and `run` refuses it to the
/// case without the rest run it was analysed with; nothing is simulated.
fn finished_jobs_are_not_run_again(
    case: &std::path::Path,
    out: &std::path::Path,
    deeper: &std::path::Path,
) {
    let job = out.join("heave-w2.5057");
    let stamp = || {
        std::fs::metadata(job.join("forces.csv"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let forces_written = stamp();
    let table = || std::fs::read_to_string(out.join("coefficients.csv")).unwrap();
    let analysed = table();
    let run = |case: &std::path::Path| {
        common::bin()
            .args(["run", "--mode", "heave", "--omega", "2.5057"])
            .arg(case)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap()
    };
    let again = run(case);
    let said = ok(&again);
    assert!(said.contains("finished before"), "{said}");
    let stiffer = out.join("stiffer.toml");
    let text = std::fs::read_to_string(case).unwrap();
    let changed = text.replacen("[fluid]\n", "[fluid]\nalpha = 0.02\n", 1);
    assert_ne!(changed, text);
    std::fs::write(&stiffer, changed).unwrap();
    // the same tank and scheme round another hull section
    let rounded = out.join("rounded.toml");
    let changed = text.replacen("draft = 1.0\n", "draft = 1.0\nbilge_radius = 0.25\n", 1);
    assert_ne!(changed, text);
    std::fs::write(&rounded, changed).unwrap();
    for (other, key) in [
        (deeper, "tank.depth = 5"),
        (stiffer.as_path(), "fluid.alpha = 0.01"),
        (rounded.as_path(), "hull.bilge_radius = 0.0"),
    ] {
        let refused = run(other);
        let sweep = common::bin()
            .args(["sweep", "--quiet"])
            .arg(other)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap();
        for o in [&refused, &sweep] {
            let e = String::from_utf8_lossy(&o.stderr);
            assert!(
                !o.status.success() && e.contains(key) && e.contains("--rerun"),
                "{e}"
            );
        }
        // nor is the rest run taken for the changed case's
        let rest = common::bin()
            .args([
                "run", "--mode", "heave", "--omega", "2.5057", "--rest", "--quiet",
            ])
            .arg(other)
            .arg("--out")
            .arg(out)
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&rest.stderr);
        assert!(
            !rest.status.success() && e.contains("rest-w2.5057") && e.contains(key),
            "{e}"
        );
    }
    // the case without its rest run: the job was analysed with it subtracted
    let without = out.join("without-rest.toml");
    let plain = text.replacen("rest_run = true\n", "", 1);
    assert_ne!(plain, text);
    std::fs::write(&without, plain).unwrap();
    let e = String::from_utf8_lossy(&run(&without).stderr).into_owned();
    assert!(
        e.contains("radiation.rest_run = false") && e.contains("--reanalyse"),
        "{e}"
    );
    assert_eq!(stamp(), forces_written, "the job was simulated again");
    assert_eq!(table(), analysed);
}

/// The default case on plain DBC at h = 1.3 dx, three periods in a tank of 0.3 λ of wave
/// and damping zone, one wave probe 0.2 λ out: the fastest whole job the tests run,
/// refused as a short tank unless its frequency accepts that.
fn short_tank_text() -> String {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("cases/default.toml")).unwrap();
    let short = common::with_plain_dbc(&text)
        .split("[reference]")
        .next()
        .unwrap()
        .replace(
            "periods = 8\n",
            "periods = 3\nramp_periods = 1.0\ntransient_periods = 0.5\n",
        )
        .replace("wave_zone_wavelengths = 2.0", "wave_zone_wavelengths = 0.3")
        .replace(
            "damping_zone_wavelengths = 1.0",
            "damping_zone_wavelengths = 0.3",
        )
        .replace("wave_probes = [0.5, 1.0]", "wave_probes = [0.2]");
    for changed in [
        "periods = 3\n",
        "wave_zone_wavelengths = 0.3",
        "damping_zone_wavelengths = 0.3",
        "wave_probes = [0.2]",
    ] {
        assert!(short.contains(changed), "{changed} not set in\n{short}");
    }
    short
}

/// [`short_tank_text`] at the frequencies `omegas`, each accepting its short tank.
fn short_tank_case(omegas: &[&str]) -> String {
    let frequencies = format!("frequencies = [{}]", omegas.join(", "));
    let mut case_text = short_tank_text().replace("frequencies = [2.5057]", &frequencies);
    assert!(case_text.contains(&frequencies), "{case_text}");
    for omega in omegas {
        case_text = case_text.replace(
            "[radiation.tank]",
            &format!(
                "[[radiation.overrides]]\nomega = {omega}\naccept_short_tank = true\n\n[radiation.tank]"
            ),
        );
    }
    case_text
}

/// `sweep --jobs 2` runs two jobs as child processes at once, reports their progress
/// lines while they run (from the `progress.txt` each keeps in its folder), and collects
/// both into the table; a report interval that is not a positive number is refused.
/// Then one of the jobs, run again and killed part-way, resumes from its last
/// checkpoint (a tenth of the run in: the default interval of a job shorter than 50
/// periods) to the same force, energy and wave histories, window values and
/// coefficients as the sweep's job (a job's results do not depend on its threads).
#[test]
fn a_parallel_sweep_reports_progress_and_a_killed_job_resumes_to_its_result() {
    let _slot = common::solver_slot();
    let case_text = short_tank_case(&["2.5057", "3.1321"]);
    let dir = common::temp_dir("rad", "parallel-sweep");
    let case = dir.join("two.toml");
    std::fs::write(&case, &case_text).unwrap();
    let out = dir.join("out");
    let sweep = |every: &str| {
        common::bin()
            .args(["sweep", "--jobs", "2", &format!("--progress-every={every}")])
            .arg(&case)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    for bad in ["0", "-1", "inf"] {
        let o = sweep(bad);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && e.contains(&format!("--progress-every = {bad}")),
            "{e}"
        );
    }
    assert!(!out.exists(), "a refused sweep started its jobs");
    let said = ok(&sweep("1"));
    let jobs = ["heave-w2.5057", "heave-w3.1321"];
    for job in jobs {
        assert!(
            said.contains(&format!("started {job} (1 threads)"))
                && said.contains(&format!("finished {job}")),
            "{said}"
        );
        let last = std::fs::read_to_string(out.join(job).join("progress.txt")).unwrap();
        assert!(last.starts_with("finished at step "), "{job}: {last}");
    }
    // at least one report while a job ran, in the progress file's words
    let reports: Vec<&str> = said
        .lines()
        .filter(|l| jobs.iter().any(|j| l.starts_with(&format!("  {j}: "))))
        .collect();
    assert!(
        reports
            .iter()
            .any(|l| l.contains(" %, step ") && l.contains("particle-steps/s, ETA ")),
        "{said}"
    );
    let table = std::fs::read_to_string(out.join("coefficients.csv")).unwrap();
    for omega in ["2.5057", "3.1321"] {
        assert!(
            table
                .lines()
                .any(|l| l.starts_with(&format!("heave,heave,{omega},"))),
            "{table}"
        );
    }
    killed_job_resumes_to_the_result_of(&case, &out, "heave-w2.5057", &dir.join("broken"));
}

/// Runs `job` of `case` into `broken`, kills it after its first checkpoint, resumes it,
/// and compares it with the finished job of the same name in `whole`.
fn killed_job_resumes_to_the_result_of(
    case: &std::path::Path,
    whole: &std::path::Path,
    job: &str,
    broken: &std::path::Path,
) {
    let omega = job.split("-w").nth(1).unwrap();
    let run = || {
        let mut c = common::bin();
        c.args(["run", "--mode", "heave", "--omega", omega, "--quiet"])
            .arg(case)
            .arg("--out")
            .arg(broken);
        c
    };
    let mut child = run()
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let checkpoint = broken.join(job).join("checkpoint.bin");
    let waited = std::time::Instant::now();
    while !checkpoint.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the job ended before its first checkpoint"
        );
        assert!(
            waited.elapsed().as_secs() < 600,
            "no checkpoint in 10 minutes"
        );
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !broken.join(job).join("result.json").exists(),
        "the job finished before it was killed"
    );
    let said = ok(&run().arg("--resume").output().unwrap());
    // three periods at 2.5057 rad/s: 7.52 s, the first checkpoint at 0.75 s
    let resumed_at = common::resumed_at(&said, job);
    assert!(
        (0.7..3.8).contains(&resumed_at),
        "resumed at t = {resumed_at}"
    );
    for file in ["forces.csv", "energy.csv", "waves.csv", "windows.csv"] {
        let a = std::fs::read(whole.join(job).join(file)).unwrap();
        let b = std::fs::read(broken.join(job).join(file)).unwrap();
        assert!(
            a == b,
            "{file} differs between the whole and the resumed job"
        );
    }
    let result = |out: &std::path::Path| {
        let text = std::fs::read_to_string(out.join(job).join("result.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        (v["result"].clone(), v["steps"].clone())
    };
    assert_eq!(result(whole), result(broken));
}

/// The rectangle's cases with α = 0 and particle shifting, sharp and with rounded
/// bilges, pass `check` with their frequencies, and `check` says that the GPU backend
/// would run their whole step there, shifting included.
#[test]
fn check_accepts_the_shifting_rectangle_cases() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    for (case, jobs) in [
        (
            "heave-rectangle-shifting.toml",
            &["heave-w1.8793", "heave-w2.5057", "heave-w3.1321"][..],
        ),
        // the same scheme on the section with rounded bilges
        (
            "heave-rectangle-bilge.toml",
            &["heave-w1.8793", "heave-w2.5057", "heave-w3.1321"][..],
        ),
    ] {
        let s = ok(&common::bin()
            .arg("check")
            .arg(root.join("cases").join(case))
            .output()
            .unwrap());
        for job in jobs {
            assert!(s.contains(job), "{case}: {s}");
        }
        assert!(
            s.contains("the whole step runs on the GPU") && s.contains("consistent"),
            "{case}: {s}"
        );
        // both run their longest wave in the 8 m tank (the rounded case by an override)
        let longest = s.lines().find(|l| l.starts_with("heave-w1.8793")).unwrap();
        let depth: f64 = longest.split_whitespace().nth(2).unwrap().parse().unwrap();
        assert_eq!(depth, 8.0, "{case}: {longest}");
    }
}

/// A `[reference]` CSV whose record line names another hull or water than the case's is
/// refused by `check` and by `sweep` before any job runs, naming the key; so is one
/// computed in deep water for a job whose tank is too shallow for its wave, or in
/// another finite depth; a record line that is not an inline table is refused naming its
/// line. `check` lists a wrong table among the case's other problems.
#[test]
fn a_reference_for_another_hull_is_refused_before_the_sweep() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = common::temp_dir("rad", "reference-hull");
    let refs = root.join("cases").join("reference");
    // the edit must apply, so a changed case file cannot leave a row testing nothing
    let edit = |text: &str, from: &str, to: &str| {
        assert!(text.contains(from), "no `{from}` in\n{text}");
        text.replacen(from, to, 1)
    };
    let absolute = common::with_shipped_reference;
    let bilge = std::fs::read_to_string(root.join("cases/heave-rectangle-bilge.toml")).unwrap();
    let sharp = std::fs::read_to_string(root.join("cases/default.toml")).unwrap();
    let barge = std::fs::read_to_string(root.join("cases/barge-quick.toml")).unwrap();
    let paper = std::fs::read_to_string(root.join("cases/barge-paper.toml")).unwrap();
    let broken_csv = dir.join("broken.csv");
    let table = std::fs::read_to_string(refs.join("heave-rectangle-bt2.csv")).unwrap();
    let broken = edit(
        &table,
        "# reference for: {",
        "# reference for: hull.breadth = 2.0 {",
    );
    std::fs::write(&broken_csv, broken).unwrap();
    for (name, text, key) in [
        (
            "smaller-bilge",
            edit(
                &absolute(&bilge),
                "bilge_radius = 0.5",
                "bilge_radius = 0.25",
            ),
            "hull.bilge_radius = 0.5",
        ),
        (
            "rounded-on-sharp-reference",
            edit(
                &absolute(&sharp),
                "draft = 1.0\n",
                "draft = 1.0\nbilge_radius = 0.5\n",
            ),
            "hull.bilge_radius = 0.0",
        ),
        (
            "sea-water",
            edit(&absolute(&sharp), "density = 1000.0", "density = 1025.0"),
            "water.density = 1000.0",
        ),
        (
            // ω' = 0.6 without the override to the 8 m tank: 5 m is 0.29 of its wave
            "shallow-for-deep-water",
            edit(
                &absolute(&bilge),
                "[[radiation.overrides]]\nomega = 1.8793\ndepth = 8.0\n",
                "",
            ),
            "computed in deep water (radiation.depth = inf on its `# reference for:` line), but job heave-w1.8793 runs in 5 m",
        ),
        (
            "barge-in-deeper-water",
            edit(&absolute(&barge), "depth = 15.0", "depth = 20.0"),
            "computed in water 15 m deep",
        ),
        (
            // the paper's 0.6 rad/s in 30.69 m, where its table's rows are in 61.64 m
            "paper-barge-at-0.6-in-shallower-water",
            edit(
                &absolute(&paper),
                "omega = 0.6\namplitude = 1.0\ndepth = 61.64\n",
                "omega = 0.6\namplitude = 1.0\n",
            ),
            "its rows at ω = 0.6 were computed in water 61.64 m deep (their depth column), but job heave-w0.6000 runs in 30.69 m",
        ),
        (
            "broken-record",
            edit(
                &sharp,
                "csv = \"reference/heave-rectangle-bt2.csv\"",
                &format!("csv = \"{}\"", broken_csv.display()),
            ),
            "inline TOML table",
        ),
    ] {
        let case = dir.join(format!("{name}.toml"));
        std::fs::write(&case, &text).unwrap();
        let e = common::refused(common::bin().arg("check").arg(&case), name);
        assert!(
            e.contains(key) && e.contains("reference.csv"),
            "{name}: {e}"
        );
        let out = dir.join(name);
        let e = common::refused(
            common::bin()
                .args(["sweep", "--quiet"])
                .arg(&case)
                .arg("--out")
                .arg(&out),
            name,
        );
        assert!(e.contains(key), "{name}: {e}");
        let written = std::fs::read_dir(&out).map(|d| d.count()).unwrap_or(0);
        assert_eq!(written, 0, "{name}: the sweep wrote into {}", out.display());
    }
    // check lists a wrong table with the case's other problems, not before them
    let both = dir.join("both.toml");
    let text = edit(
        &absolute(&bilge),
        "bilge_radius = 0.5",
        "bilge_radius = 0.25",
    );
    std::fs::write(&both, edit(&text, "amplitude = 0.1", "amplitude = 1.5")).unwrap();
    let e = common::refused(common::bin().arg("check").arg(&both), "both");
    assert!(
        e.contains("the case is inconsistent")
            && e.contains("hull.bilge_radius = 0.5")
            && e.contains("(radiation.amplitude)"),
        "{e}"
    );
    // and sweep and run refuse what check lists, before simulating anything
    let amplitude = dir.join("amplitude.toml");
    std::fs::write(
        &amplitude,
        edit(&absolute(&bilge), "amplitude = 0.1", "amplitude = 1.5"),
    )
    .unwrap();
    let out = dir.join("amplitude-out");
    for args in [
        vec!["sweep", "--quiet"],
        vec!["run", "--quiet", "--mode", "heave", "--omega", "2.5057"],
        vec![
            "run", "--quiet", "--rest", "--mode", "heave", "--omega", "2.5057",
        ],
    ] {
        let e = common::refused(
            common::bin()
                .args(&args)
                .arg(&amplitude)
                .arg("--out")
                .arg(&out),
            "too large an amplitude",
        );
        assert!(
            e.contains("the case is inconsistent")
                && e.contains("heave-w2.5057: amplitude 1.5")
                && e.contains("(radiation.amplitude)"),
            "{args:?}: {e}"
        );
        // run names one job, so only that job's problem
        assert_eq!(
            args[0] == "run",
            !e.contains("heave-w1.8793"),
            "{args:?}: {e}"
        );
    }
    let written = std::fs::read_dir(&out).map(|d| d.count()).unwrap_or(0);
    assert_eq!(written, 0, "written into {}", out.display());
    // the case's own table passes, and check says what it compared
    let own = dir.join("own.toml");
    std::fs::write(&own, absolute(&bilge)).unwrap();
    let s = ok(&common::bin().arg("check").arg(&own).output().unwrap());
    assert!(
        s.contains("3 rows, computed for this case's hull.bilge_radius")
            && s.contains("in deep water, as every job's tank is"),
        "{s}"
    );
}

/// The circular section's case passes `check`, which lays out its rings and counts them.
#[test]
fn check_accepts_the_circular_section_cases() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    // the half-immersed circle keeps h = 1.3 dx and is warned of its rough hull; the
    // submerged one runs at h = 2 dx, smooth enough for no warning
    for (case, rough) in [
        ("heave-circle.toml", true),
        ("heave-circle-submerged.toml", false),
    ] {
        let s = ok(&common::bin()
            .arg("check")
            .arg(root.join("cases").join(case))
            .output()
            .unwrap());
        assert!(
            s.contains("heave-w2.5057") && s.contains("consistent"),
            "{case}: {s}"
        );
        assert!(s.contains("wall roughness at h = "), "{case}: {s}");
        assert_eq!(s.contains("warning: above 1e-3"), rough, "{case}: {s}");
    }
    // a submerged circle's amplitude is bounded by the water over its top (2 m here)
    let base = common::with_shipped_reference(
        &std::fs::read_to_string(root.join("cases/heave-circle-submerged.toml")).unwrap(),
    );
    let dir = common::temp_dir("rad", "check-submerged");
    let case = dir.join("deep.toml");
    std::fs::write(&case, base.replace("amplitude = 0.1", "amplitude = 2.5")).unwrap();
    let out = common::bin().arg("check").arg(&case).output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success()
            && e.contains("radiation.amplitude")
            && e.contains("water over the submerged section's top"),
        "{e}"
    );
}

/// `check` warns of boundary layers more than a spacing short of the kernel's reach 2h.
#[test]
fn check_warns_of_walls_thinner_than_the_kernel() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let base = common::with_shipped_reference(
        &std::fs::read_to_string(root.join("cases/default.toml")).unwrap(),
    );
    // the default case runs at h = 2 dx with 4 layers
    assert!(base.contains("h_coefficient = 2.0\n") && base.contains("layers = 4 "));
    let dir = common::temp_dir("rad", "check-layers");
    for (h, layers, warned) in [
        ("1.3", "2", false),
        ("2.0", "2", true),
        ("2.0", "3", false),
        ("2.0", "4", false),
    ] {
        let text = base
            .replace("h_coefficient = 2.0\n", &format!("h_coefficient = {h}\n"))
            .replace("layers = 4 ", &format!("layers = {layers} "));
        let case = dir.join(format!("h{h}-l{layers}.toml"));
        std::fs::write(&case, text).unwrap();
        let s = ok(&common::bin().arg("check").arg(&case).output().unwrap());
        assert!(s.contains("the case is consistent"), "{s}");
        assert_eq!(
            s.contains("boundary layers are thinner than the kernel's reach"),
            warned,
            "h = {h} dx, {layers} layers: {s}"
        );
    }
}

#[test]
fn check_prints_the_jobs_and_refuses_inconsistent_cases() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = ok(&common::bin()
        .arg("check")
        .arg(root.join("cases/barge-quick.toml"))
        .output()
        .unwrap());
    for j in [
        "heave-w1.6000",
        "pitch-w1.8000",
        "2VB-w2.0000",
        "3VB-w1.6000",
    ] {
        assert!(s.contains(j), "{s}");
    }
    let base = common::with_shipped_reference(
        &std::fs::read_to_string(root.join("cases/barge-quick.toml")).unwrap(),
    );
    let dir = common::temp_dir("rad", "check");
    for (from, to, key) in [
        (
            "frequencies = [1.6, 1.8, 2.0]",
            "frequencies = [1.6, -1.0]",
            "radiation.frequencies[1]",
        ),
        (
            "modes = [\"heave\", \"pitch\", \"2VB\", \"3VB\"]",
            "modes = [\"heave\", \"4VB\"]",
            "radiation.modes[1]",
        ),
        ("amplitude = 0.2 ", "amplitude = 9.0 ", "amplitude"),
        ("depth = 15.0", "depth = 3.0", "depth"),
        // the barge's corners are sharp; rounded bilges are for 2-D sections
        (
            "draft = 5.575",
            "draft = 5.575\nbilge_radius = 1.0",
            "hull.bilge_radius",
        ),
        // the phase average's grid lies in a section's plane
        (
            "[radiation.tank]",
            "[radiation.phase_average]\n\n[radiation.tank]",
            "radiation.phase_average: needs a quasi-2-D section run (radiation.section_layers)",
        ),
        (
            "[radiation.tank]",
            "[radiation.phase_average]\nphases = 8\nbins = 3\n\n[radiation.tank]",
            "bins",
        ),
        // the damped settling must end before the motion starts (here at once)
        (
            "\ndx = 1.39375 ",
            "\nsettling = { time = 1.0, rate = 2.0 }\ndx = 1.39375 ",
            "fluid.settling.time = 1 s runs past the start of the motion",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let case = dir.join("case.toml");
        std::fs::write(&case, base.replace(from, to)).unwrap();
        let o = common::bin().arg("check").arg(&case).output().unwrap();
        assert!(!o.status.success(), "{to} accepted");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(key), "{to}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn every_shipped_reference_table_reads() {
    // a table that does not parse (a tool's log line at its top, say) would stop its
    // case's check and sweep; and each names the hull it belongs to, so `check`
    // compares it with the case's
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut tables = 0;
    for entry in std::fs::read_dir(&root).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let case: toml::Value = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let Some(csv) = case
            .get("reference")
            .and_then(|r| r.get("csv"))
            .and_then(|c| c.as_str())
        else {
            continue;
        };
        let rows = coupling::table::read_csv(&root.join(csv))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!rows.is_empty(), "{}: {csv} has no rows", path.display());
        let text = std::fs::read_to_string(root.join(csv)).unwrap();
        let record = text
            .lines()
            .find(|l| l.starts_with("# reference for: {"))
            .unwrap_or_else(|| panic!("{}: {csv} names no hull", path.display()));
        // and the depth: on the record line, or, for a table of several depths (the
        // paper barge's), on every row
        let by_row = coupling::table::parse_csv(&text, csv).unwrap();
        assert!(
            record.contains("radiation.depth = ") || by_row.iter().all(|r| r.depth.is_some()),
            "{}: {csv} names no depth: {record}",
            path.display()
        );
        for r in &rows {
            assert!(
                r.omega > 0.0 && r.added_mass.is_finite() && r.damping.is_finite(),
                "{}: {csv}: {r:?}",
                path.display()
            );
        }
        tables += 1;
    }
    assert!(tables >= 6, "only {tables} reference tables found");
}

#[test]
fn every_shipped_run_case_passes_check() {
    // a shipped case that `check` refuses cannot be run as shipped; the cases without a
    // [radiation] or [coupled] table are inputs of `modes` and `simulate`, and check
    // says so
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut checked = Vec::new();
    let mut others = Vec::new();
    for entry in std::fs::read_dir(root.join("cases")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let case: toml::Value = toml::from_str(&text).unwrap();
        let o = common::bin().arg("check").arg(&path).output().unwrap();
        let (out, err) = (
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr),
        );
        assert!(
            o.status.success() && out.contains("the case is consistent"),
            "{}: {out}\n{err}",
            path.display()
        );
        if case.get("radiation").is_none() && case.get("coupled").is_none() {
            let kind = if case.get("fluid").is_some() {
                "fluid-only case (`simulate`)"
            } else {
                "dry-modes case (`modes`)"
            };
            assert!(out.contains(kind), "{}: {out}", path.display());
            others.push(path);
            continue;
        }
        checked.push((path, out.to_string()));
    }
    assert!(checked.len() >= 12, "only {} cases checked", checked.len());
    assert!(others.len() >= 2, "{others:?}");
    // the paper's short tanks at 0.2 and 0.4 rad/s are run knowingly, and check says so
    // for each of the four modes at both
    let (_, paper) = checked
        .iter()
        .find(|(p, _)| p.ends_with("barge-paper.toml"))
        .expect("barge-paper.toml checked");
    for w in ["0.2000", "0.4000"] {
        let runs_past = paper
            .lines()
            .filter(|l| l.contains(&format!("-w{w}: the analysis window")))
            .filter(|l| l.contains("runs past the return of waves reflected"))
            .count();
        assert_eq!(runs_past, 4, "ω = {w}:\n{paper}");
    }
    assert!(!paper.contains("-w0.6000: the analysis window"), "{paper}");
    // and none runs on past its steady window, simulating what the analysis drops
    for (path, out) in &checked {
        assert!(
            !out.contains("which the analysis does not use"),
            "{}: {out}",
            path.display()
        );
    }
}

/// A case whose `periods` outlasts the tank's reflections is warned of by `check`, with
/// the time the analysis would not use and the `periods` that would end the run there;
/// without `periods` the run ends there by itself and nothing is said.
#[test]
fn check_warns_of_a_run_longer_than_its_steady_window() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let base = common::with_shipped_reference(
        &std::fs::read_to_string(root.join("cases/barge-quick.toml")).unwrap(),
    );
    let dir = common::temp_dir("rad", "long-run");
    let long = base.replacen("ramp_periods = 1.5", "ramp_periods = 1.5\nperiods = 12", 1);
    assert_ne!(long, base);
    let path = dir.join("long.toml");
    std::fs::write(&path, &long).unwrap();
    let out = ok(&common::bin().arg("check").arg(&path).output().unwrap());
    let warned: Vec<&str> = out
        .lines()
        .filter(|l| l.contains("which the analysis does not use"))
        .collect();
    // every mode at every frequency: each tank's reflections are back before 12 periods
    assert_eq!(warned.len(), 12, "{out}");
    let line = warned
        .iter()
        .find(|l| l.contains("heave-w1.6000"))
        .expect("the heave job at 1.6 rad/s");
    // 12 periods of 2π/1.6 s = 47.1 s; the steady window ends at the reflections' return
    assert!(line.contains("the run lasts to 47.1 s"), "{line}");
    let periods: f64 = line
        .rsplit("radiation.periods = ")
        .next()
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no periods in {line}"));
    assert!(periods > 4.0 && periods < 12.0, "{line}");
    // that many periods is the run without `periods`: no warning, the same window
    let fitted = dir.join("fitted.toml");
    std::fs::write(
        &fitted,
        base.replacen(
            "ramp_periods = 1.5",
            &format!("ramp_periods = 1.5\nperiods = {periods}"),
            1,
        ),
    )
    .unwrap();
    let fitted_out = ok(&common::bin().arg("check").arg(&fitted).output().unwrap());
    let plain = dir.join("plain.toml");
    std::fs::write(&plain, &base).unwrap();
    let plain_out = ok(&common::bin().arg("check").arg(&plain).output().unwrap());
    let _ = std::fs::remove_dir_all(&dir);
    let window = |text: &str| {
        text.lines()
            .find(|l| l.starts_with("heave-w1.6000"))
            .and_then(|l| l.rsplit_once("  "))
            .map(|(_, w)| w.to_string())
            .unwrap_or_else(|| panic!("no heave-w1.6000 row in {text}"))
    };
    for text in [&fitted_out, &plain_out] {
        assert!(!text.contains("which the analysis does not use"), "{text}");
        assert_eq!(window(text), window(&out));
    }
}

#[test]
fn a_short_tank_is_refused_unless_the_frequency_accepts_it() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = common::temp_dir("rad", "short-tank");
    let paper = std::fs::read_to_string(root.join("cases/barge-paper.toml")).unwrap();
    let absolute = common::with_shipped_reference(&paper);
    let strip = |text: &str, from: &str, to: &str| {
        assert!(text.contains(from), "no `{from}`");
        text.replacen(from, to, 1)
    };
    // without the acceptance at 0.4 rad/s: the wave zone and the window are refused
    let refused = strip(
        &absolute,
        "wave_zone = 132.1\naccept_short_tank = true\n",
        "wave_zone = 132.1\n",
    );
    let case = dir.join("refused.toml");
    std::fs::write(&case, &refused).unwrap();
    let e = common::refused(common::bin().arg("check").arg(&case), "refused");
    for mode in ["heave", "pitch", "2VB", "3VB"] {
        assert!(
            e.contains(&format!(
                "{mode}-w0.4000: the steady window 15.7–26.1 s is shorter than a period"
            )) && e.contains(&format!(
                "{mode}-w0.4000: the wave zone (132.0 m) is under half a wavelength"
            )),
            "{mode}: {e}"
        );
    }
    assert!(e.contains("set accept_short_tank = true"), "{e}");
    assert!(!e.contains("-w0.2000"), "{e}");
    // 0.2 rad/s without its half-period ramp: 60 s holds no period after a whole one
    let long_ramp = strip(&absolute, "ramp_periods = 0.5\n", "");
    let case = dir.join("long-ramp.toml");
    std::fs::write(&case, &long_ramp).unwrap();
    let e = common::refused(common::bin().arg("check").arg(&case), "long ramp");
    assert!(
        e.contains("heave-w0.2000: the analysis window 31.4–60.0 s is shorter than a period")
            && e.contains("shorten its ramp (ramp_periods)"),
        "{e}"
    );
    // a negative ramp is refused naming the override's key
    let negative = strip(&absolute, "ramp_periods = 0.5\n", "ramp_periods = -1.0\n");
    let case = dir.join("negative.toml");
    std::fs::write(&case, &negative).unwrap();
    let e = common::refused(common::bin().arg("check").arg(&case), "negative ramp");
    assert!(
        e.contains("radiation.overrides[0].ramp_periods") && e.contains("must be ≥ 0"),
        "{e}"
    );
}

/// A sweep in a knowingly short tank: with 0.3 λ of wave zone and of damping zone (3 m
/// each on the lattice) the reflections are back at the hull after about 2.4 periods,
/// inside a window of 1.5-3 periods. Without `accept_short_tank` the case is refused;
/// with it the sweep runs, says which jobs ran past the reflections, and marks their
/// rows. A wave probe beyond the wave zone is refused by `check`.
#[test]
fn a_sweep_in_an_accepted_short_tank_marks_its_coefficients() {
    let _slot = common::solver_slot();
    let short = short_tank_text();
    let dir = common::temp_dir("rad", "short-sweep");
    let refused = dir.join("refused.toml");
    std::fs::write(&refused, &short).unwrap();
    let e = common::refused(common::bin().arg("check").arg(&refused), "short tank");
    assert!(
        e.contains("heave-w2.5057: the steady window")
            && e.contains("set accept_short_tank = true"),
        "{e}"
    );
    let accepted = short.replace(
        "[radiation.tank]",
        "[[radiation.overrides]]\nomega = 2.5057\naccept_short_tank = true\n\n[radiation.tank]",
    );
    // a probe a wavelength out lies beyond this tank's 0.3 λ of wave zone
    let far = dir.join("far-probe.toml");
    std::fs::write(
        &far,
        accepted.replace("wave_probes = [0.2]", "wave_probes = [0.2, 1.0]"),
    )
    .unwrap();
    let e = common::refused(common::bin().arg("check").arg(&far), "far probe");
    assert!(
        e.contains("radiation.wave_probes[1] = 1 λ (9.79 m from the hull's side) lies beyond the wave zone (3.00 m)")
            && !e.contains("wave_probes[0]"),
        "{e}"
    );
    let case = dir.join("accepted.toml");
    std::fs::write(&case, &accepted).unwrap();
    let out = dir.join("out");
    let o = common::bin()
        .args(["sweep", "--quiet"])
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    ok(&o);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("1 of 1 jobs were analysed past the return of waves reflected")
            && err.contains("heave-w2.5057"),
        "{err}"
    );
    let csv = std::fs::read_to_string(out.join("coefficients.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(
        lines.next().unwrap().ends_with(",past_reflections"),
        "{csv}"
    );
    assert!(lines.next().unwrap().ends_with(",true"), "{csv}");
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("heave-w2.5057/result.json")).unwrap(),
    )
    .unwrap();
    let window = &report["result"]["window"];
    let period = 2.0 * std::f64::consts::PI / 2.5057;
    // the window runs to the run's end, past the reflections' return at 2.4 periods
    assert!(
        report["result"]["past_reflections"] == true && window[1].as_f64().unwrap() > 2.45 * period,
        "{report}"
    );
    assert!(out.join("plots/A_heave_heave.png").exists());
}

/// `check` lists the GPUs by the index `HYDROELASTIC_GPU_ADAPTER` takes and says which
/// one a run of the case's backend (or `--backend`) would take; a CPU case that does not
/// set the variable touches no GPU and says nothing of them.
#[test]
fn check_lists_the_gpus_a_run_could_take() {
    let dir = common::temp_dir("rad", "check-gpus");
    let case = dir.join("c.toml");
    std::fs::write(&case, short_tank_case(&["2.5057"])).unwrap();
    let check = |backend: &str, index: Option<&str>| {
        let mut cmd = common::bin();
        cmd.arg("check").arg(&case).args(["--backend", backend]);
        cmd.env_remove("HYDROELASTIC_GPU_ADAPTER");
        if let Some(k) = index {
            cmd.env("HYDROELASTIC_GPU_ADAPTER", k);
        }
        ok(&cmd.output().unwrap())
    };
    let cpu = check("cpu", None);
    assert!(
        !cpu.contains("GPU adapter") && !cpu.contains("GPUs by"),
        "{cpu}"
    );
    let cpu_set = check("cpu", Some("0"));
    assert!(
        cpu_set.contains("the case's backend is cpu, so HYDROELASTIC_GPU_ADAPTER is not read"),
        "{cpu_set}"
    );
    let far = check("gpu", Some("99"));
    assert!(
        far.contains("a run is refused: HYDROELASTIC_GPU_ADAPTER asks for GPU 99"),
        "{far}"
    );
    let bad = check("auto", Some("x"));
    assert!(
        bad.contains("a run is refused: ") && bad.contains("`x`"),
        "{bad}"
    );
    let gpu = check("gpu", None);
    if fluid_sph::gpu::GpuContext::new().is_ok() {
        assert!(
            gpu.contains("GPUs by HYDROELASTIC_GPU_ADAPTER index: 0: ")
                && gpu.contains("a run takes the adapter wgpu offers first"),
            "{gpu}"
        );
        let first = check("auto", Some("0"));
        assert!(first.contains("a run takes GPU 0"), "{first}");
    } else {
        if std::env::var_os("HYDROELASTIC_REQUIRE_GPU").is_some() {
            panic!("HYDROELASTIC_REQUIRE_GPU is set but there is no adapter");
        }
        assert!(
            gpu.contains("no GPU adapter; a gpu run is refused"),
            "{gpu}"
        );
        assert!(check("auto", None).contains("an auto run takes the CPU"));
    }
}

/// A parallel sweep whose job fails starts no further job, lets the running ones end,
/// and fails naming each failed job and how many were not started; a job's own error
/// reaches the user after its name. Here the first two of three jobs find a damaged
/// checkpoint in their folders, so they fail before they simulate anything.
#[test]
fn a_parallel_sweep_with_a_failed_job_starts_no_more_and_names_it() {
    let case_text = short_tank_case(&["2.5057", "3.1321", "2.8"]);
    let dir = common::temp_dir("rad", "parallel-failed");
    let case = dir.join("three.toml");
    std::fs::write(&case, &case_text).unwrap();
    let out = dir.join("out");
    for job in ["heave-w2.5057", "heave-w3.1321"] {
        std::fs::create_dir_all(out.join(job)).unwrap();
        std::fs::write(out.join(job).join("checkpoint.bin"), b"not a checkpoint").unwrap();
    }
    let o = common::bin()
        .args(["sweep", "--jobs", "2"])
        .arg(&case)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    for job in ["heave-w2.5057", "heave-w3.1321"] {
        assert!(e.contains(&format!("[{job}] ")), "{job}'s own error: {e}");
        assert!(e.contains(&format!("{job} (exit status: 1)")), "{e}");
    }
    assert!(e.contains("1 not started"), "{e}");
    assert!(
        !out.join("heave-w2.8000").exists(),
        "a job started after two had failed"
    );
}

/// `validate convergence` on the short-tank case at dx = T/3, T/4 and T/5: one sweep per
/// spacing in its own folder, the table of a', b' and the wave damping per spacing
/// against the case's potential flow, each quantity's order and limit, and the plot;
/// a second call reads the finished jobs back and writes the same table.
#[test]
fn the_convergence_study_runs_a_sweep_per_spacing_and_fits_the_order() {
    let _slot = common::solver_slot();
    let out = common::temp_dir("rad", "convergence");
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let case = out.join("short.toml");
    let text = short_tank_case(&["2.5057"])
        + &format!(
            "\n[reference]\ncsv = \"{}\"\n",
            root.join("cases/reference/heave-rectangle-bt2.csv")
                .display()
        );
    std::fs::write(&case, text).unwrap();
    let study = || {
        ok(&common::bin()
            .args([
                "validate",
                "convergence",
                "--quiet",
                "--resolution",
                "3,4,5",
                "--omega",
                "0.8",
                "--case",
            ])
            .arg(&case)
            .arg("--out")
            .arg(&*out)
            .output()
            .unwrap())
    };
    let said = study();
    for n in [3, 4, 5] {
        assert!(
            out.join(format!("short/T{n}/heave-w2.5057/result.json"))
                .exists(),
            "{said}"
        );
    }
    let table = std::fs::read_to_string(out.join("convergence.csv")).unwrap();
    let rows: Vec<Vec<&str>> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3, "{table}");
    for (row, n) in rows.iter().zip([3, 4, 5]) {
        assert_eq!(&row[..3], &["short", "0.8", &n.to_string()], "{table}");
        let value = |k: usize| row[k].parse::<f64>().unwrap();
        // a plumbing test at 3-5 particles across the draft, three periods: a' within
        // a factor 3 of potential flow's 0.825, a positive damping; the windows' errors
        // need two windows a period apart, which three periods do not give (NaN)
        assert!(value(4) > 0.825 / 3.0 && value(4) < 3.0 * 0.825, "{table}");
        assert!(value(6) > 0.0 && value(8) > 0.0, "{table}");
        assert!(value(5).is_nan() || value(5) > 0.0, "{table}");
        assert_eq!(value(9), 0.825, "{table}");
    }
    let summary = std::fs::read_to_string(out.join("convergence_summary.csv")).unwrap();
    let quantities: Vec<&str> = summary
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(quantities, ["a'", "b'", "b'_w"], "{summary}");
    assert!(said.contains("order") && said.contains("vs ref"), "{said}");
    assert!(out.join("plots/short-convergence.png").exists());
    // the second study simulates nothing and writes the same table
    let again = study();
    assert!(
        again.contains("0 to run") || !again.contains("to run"),
        "{again}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("convergence.csv")).unwrap(),
        table
    );
}

/// `--set table.key=value` changes a case's value for one command as if the file said
/// it, and a key the case format lacks is refused naming it, with no backtrace.
#[test]
fn set_changes_a_case_value_and_names_an_unknown_key() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let case = root.join("cases/default.toml");
    let said = ok(&common::bin()
        .arg("check")
        .arg(&case)
        .args(["--set", "fluid.dx=0.125", "--set", "radiation.tank.depth=6"])
        .output()
        .unwrap());
    assert!(said.contains("dx = 0.125 m"), "{said}");
    let err = common::refused(
        common::bin()
            .arg("check")
            .arg(&case)
            .args(["--set", "fluid.dxx=0.125"]),
        "an unknown key",
    );
    assert!(
        err.contains("--set fluid.dxx") && err.contains("dxx"),
        "{err}"
    );
}
