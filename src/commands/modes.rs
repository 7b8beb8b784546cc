//! `hydroelastic modes <case>`: dry modes of the hull girder.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};

use crate::case::Case;
use crate::plot::{Chart, Series, Style, write_chart};
use coupling::dry_modes::{CaseModes, analyse};

/// Grid points of `modes.csv`.
const CSV_POINTS: usize = 241;

/// `hydroelastic check` of a dry-modes case: the modes the beam gives, their natural
/// frequencies and nodes.
pub fn check(case: &Case) -> Result<()> {
    let cm = analyse(case)?;
    println!(
        "dry-modes case (`modes`): {} modes of a {} m girder in {} elements",
        cm.report.modes.len(),
        cm.report.length,
        cm.report.elements
    );
    for m in &cm.report.modes {
        println!(
            "{:<8} ω = {:>9.4} rad/s, nodes at {}",
            m.name,
            m.omega,
            if m.nodes.is_empty() {
                "none".to_string()
            } else {
                m.nodes
                    .iter()
                    .map(|x| format!("{x:.2}"))
                    .collect::<Vec<_>>()
                    .join(", ")
                    + " m"
            }
        );
    }
    println!("the case is consistent");
    Ok(())
}

/// Runs the command: prints the table (or the JSON with `json`) and writes
/// `modes.csv`, `modes.json`, `modes.png` and `modes.svg` into `out`.
pub fn run(case: &Case, out: &Path, json: bool) -> Result<CaseModes> {
    let cm = analyse(case)?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let text = serde_json::to_string_pretty(&cm.report)?;
    std::fs::write(out.join("modes.json"), &text)
        .with_context(|| format!("cannot write {}", out.join("modes.json").display()))?;
    write_csv(&cm, &out.join("modes.csv"))?;
    let chart = Chart {
        title: format!("Dry modes ({} normalisation)", normalisation_name(&cm)),
        x_label: "x from stern (m)".into(),
        y_label: "w(x)".into(),
        note: String::new(),
        series: cm
            .fe
            .iter()
            .map(|m| Series {
                name: m.name.clone(),
                points: grid(cm.report.length).map(|x| (x, m.w(x))).collect(),
                style: Style::Line,
                errors: Vec::new(),
            })
            .collect(),
    };
    write_chart(&out.join("modes.png"), &chart)?;
    write_chart(&out.join("modes.svg"), &chart)?;
    if json {
        println!("{text}");
    } else {
        print_table(&cm);
        println!(
            "wrote modes.csv, modes.json, modes.png, modes.svg to {}",
            out.display()
        );
    }
    Ok(cm)
}

fn normalisation_name(cm: &CaseModes) -> &'static str {
    match cm.report.normalisation {
        modes::Normalisation::Bow => "unit bow displacement",
        modes::Normalisation::Mass => "unit generalised mass",
    }
}

fn grid(length: f64) -> impl Iterator<Item = f64> {
    (0..CSV_POINTS).map(move |i| length * i as f64 / (CSV_POINTS - 1) as f64)
}

fn write_csv(cm: &CaseModes, path: &Path) -> Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    let mut header = vec!["x".to_string()];
    header.extend(cm.fe.iter().map(|m| m.name.clone()));
    w.write_record(&header)?;
    for x in grid(cm.report.length) {
        let mut row = vec![format!("{x}")];
        row.extend(cm.fe.iter().map(|m| format!("{:.12e}", m.w(x))));
        w.write_record(&row)?;
    }
    w.flush()?;
    Ok(())
}

fn print_table(cm: &CaseModes) {
    let r = &cm.report;
    let mut o = std::io::stdout().lock();
    let _ = writeln!(
        o,
        "girder L = {} m, {} elements; structural mass {:.4e} kg (displaced {:.4e} kg), centre of mass {:.3} m",
        r.length, r.elements, r.total_mass, r.displaced_mass, r.centre_of_mass
    );
    let _ = writeln!(
        o,
        "{:<6} {:<8} {:>12} {:>10} {:>28} {:>4} {:>11} {:>12} {:>12}",
        "mode",
        "kind",
        "ω (rad/s)",
        "f (Hz)",
        "nodes (m)",
        "deg",
        "fit error",
        "gen. mass",
        "gen. stiff."
    );
    for m in &r.modes {
        let nodes = m
            .nodes
            .iter()
            .map(|x| format!("{x:.2}"))
            .collect::<Vec<_>>()
            .join(" ");
        let kind = match m.kind {
            modes::ModeKind::Rigid => "rigid",
            modes::ModeKind::Elastic => "elastic",
        };
        let _ = writeln!(
            o,
            "{:<6} {:<8} {:>12.5} {:>10.5} {:>28} {:>4} {:>11.3e} {:>12.5e} {:>12.5e}",
            m.name,
            kind,
            m.omega,
            m.frequency_hz,
            if nodes.is_empty() { "-".into() } else { nodes },
            m.fit.degree,
            m.fit.max_error_relative_to_bow,
            m.generalised_mass,
            m.generalised_stiffness
        );
    }
    let _ = writeln!(o, "restoring matrix C_rs (N/m per unit q):");
    for (name, row) in r.modes.iter().zip(&r.restoring_matrix) {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:>12.4e}")).collect();
        let _ = writeln!(o, "  {:<6} {}", name.name, cells.join(" "));
    }
}
