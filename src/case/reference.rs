//! `[reference]`: the coefficients a sweep's plots are compared with, and the check that
//! a reference CSV belongs to the case's hull and water.
//!
//! A CSV may carry, among its `#` comment lines, a record of what its values were
//! computed for:
//!
//! ```text
//! # reference for: { hull.section = "box", hull.breadth = 2.0, hull.draft = 1.0, water.density = 1000.0 }
//! ```
//!
//! an inline TOML table of case keys (`scripts/bem_section.py` and
//! `scripts/bem_reference.py` write it). Every key it names must match the case, so a
//! reference computed for another section, bilge radius, draft or water density is
//! refused before a sweep runs rather than silently plotted beside it. A file without
//! the line is read as before.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use coupling::Coefficient;
use serde::Deserialize;

use super::Case;

/// The comment that opens a reference CSV's record line.
pub const RECORD_PREFIX: &str = "# reference for:";

/// `[reference]`: reference coefficients (potential flow, ...) for the plots, from a CSV
/// of the `coefficients.csv` columns or a WAMIT `.1` file in this tool's mode order.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// CSV path, relative to the case file.
    pub csv: Option<PathBuf>,
    /// WAMIT `.1` path, relative to the case file.
    pub wamit: Option<PathBuf>,
}

/// A reference table as read, with what was checked of it.
#[derive(Debug, Clone)]
pub struct LoadedReference {
    /// The file, as the case names it.
    pub path: PathBuf,
    /// Its rows.
    pub rows: Vec<Coefficient>,
    /// The case keys its record line names, all of which match the case (empty without
    /// a record line, and for a WAMIT file).
    pub checked_keys: Vec<String>,
}

impl ReferenceSpec {
    /// Reads the table, and refuses a CSV whose record line names a hull or water other
    /// than the case's. `wm` and `density` dimensionalise a WAMIT file.
    pub fn load(
        &self,
        case: &Case,
        wm: &[coupling::wamit::WamitMode],
        density: f64,
    ) -> Result<LoadedReference> {
        let base = case.base_dir();
        match (&self.csv, &self.wamit) {
            (Some(p), None) => {
                let full = base.join(p);
                let rows = coupling::table::read_csv(&full)
                    .with_context(|| format!("reference.csv = \"{}\"", p.display()))?;
                let checked_keys = match read_record(&full) {
                    Ok(Some(record)) => check_record(&record, case),
                    Ok(None) => Ok(Vec::new()),
                    Err(e) => Err(e),
                }
                .with_context(|| format!("reference.csv = \"{}\"", p.display()))?;
                Ok(LoadedReference {
                    path: p.clone(),
                    rows,
                    checked_keys,
                })
            }
            (None, Some(p)) => Ok(LoadedReference {
                path: p.clone(),
                rows: coupling::wamit::read(&base.join(p), wm, density)
                    .with_context(|| format!("reference.wamit = \"{}\"", p.display()))?,
                checked_keys: Vec::new(),
            }),
            _ => bail!("[reference] needs exactly one of csv = \"...\" or wamit = \"...\""),
        }
    }
}

/// The record line of a reference CSV as a table of tables (`hull`, `water`), or `None`
/// where the file has none.
fn read_record(path: &Path) -> Result<Option<toml::Table>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}", path.display()))?;
    let Some((n, rest)) = text
        .lines()
        .enumerate()
        .find_map(|(n, l)| l.strip_prefix(RECORD_PREFIX).map(|r| (n, r)))
    else {
        return Ok(None);
    };
    let table: toml::Table = toml::from_str(&format!("record = {}", rest.trim()))
        .with_context(|| {
            format!(
                "{} line {}: the `{RECORD_PREFIX}` line must be an inline TOML table of case keys, such as {{ hull.breadth = 2.0 }}",
                path.display(),
                n + 1
            )
        })?;
    match table.get("record") {
        Some(toml::Value::Table(t)) => Ok(Some(t.clone())),
        _ => bail!(
            "{} line {}: the `{RECORD_PREFIX}` line must be an inline TOML table",
            path.display(),
            n + 1
        ),
    }
}

/// Compares every key of `record` with the case's value, and returns the keys compared.
/// Numbers agree to a relative 1e-6.
fn check_record(record: &toml::Table, case: &Case) -> Result<Vec<String>> {
    let hull = match &case.hull {
        Some(h) => toml::Value::try_from(h)?,
        None => toml::Value::Table(toml::Table::new()),
    };
    let water = toml::Value::try_from(case.water.clone().unwrap_or_default())?;
    let mut keys = Vec::new();
    for (table, entries) in record {
        let case_table = match table.as_str() {
            "hull" => &hull,
            "water" => &water,
            other => bail!(
                "its `{RECORD_PREFIX}` line names [{other}]; it may name keys of [hull] and [water]"
            ),
        };
        let Some(entries) = entries.as_table() else {
            bail!(
                "its `{RECORD_PREFIX}` line has {table} = {entries}: name keys, as {table}.key = value"
            );
        };
        for (key, want) in entries {
            let name = format!("{table}.{key}");
            let Some(have) = case_table.get(key) else {
                bail!(
                    "its `{RECORD_PREFIX}` line names {name} = {want}, which is not a key of [{table}]"
                );
            };
            if !same_value(want, have) {
                bail!(
                    "it was computed for {name} = {want}, but the case has {name} = {have}: \
                     it belongs to another hull or water (its `{RECORD_PREFIX}` line); \
                     name the reference for this case's {name}"
                );
            }
            keys.push(name);
        }
    }
    Ok(keys)
}

fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn same_value(want: &toml::Value, have: &toml::Value) -> bool {
    match (number(want), number(have)) {
        (Some(a), Some(b)) => (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-3),
        _ => want == have,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(text: &str) -> Case {
        toml::from_str(text).unwrap()
    }

    fn record(text: &str) -> toml::Table {
        toml::from_str::<toml::Table>(&format!("record = {text}")).unwrap()["record"]
            .as_table()
            .unwrap()
            .clone()
    }

    const HULL: &str = "[hull]\nlength = 1.0\nbreadth = 2.0\ndepth = 2.0\ndraft = 1.0\n\
                        bilge_radius = 0.5\n[water]\ndensity = 1000.0\n";

    #[test]
    fn a_matching_record_passes_and_names_its_keys() {
        let keys = check_record(
            &record(
                "{ hull.section = \"box\", hull.breadth = 2, hull.draft = 1.0000000001, \
                 hull.bilge_radius = 0.5, water.density = 1000.0, water.gravity = 9.81 }",
            ),
            &case(HULL),
        )
        .unwrap();
        assert_eq!(keys.len(), 6, "{keys:?}");
        assert!(keys.contains(&"water.gravity".to_string()), "{keys:?}");
    }

    #[test]
    fn another_hull_or_water_is_refused_naming_the_key() {
        for (rec, key) in [
            ("{ hull.bilge_radius = 0.0 }", "hull.bilge_radius = 0.0"),
            ("{ hull.section = \"circle\" }", "hull.section = \"circle\""),
            (
                "{ hull.breadth = 2.0, hull.draft = 1.2 }",
                "hull.draft = 1.2",
            ),
            ("{ water.density = 1025.0 }", "water.density = 1025.0"),
            ("{ hull.beam = 2.0 }", "hull.beam"),
            ("{ tank.depth = 5.0 }", "[tank]"),
        ] {
            let e = check_record(&record(rec), &case(HULL)).unwrap_err();
            assert!(format!("{e:#}").contains(key), "{rec}: {e:#}");
        }
        // the sharp box's default bilge radius is compared too
        let sharp = HULL.replace("bilge_radius = 0.5\n", "");
        check_record(&record("{ hull.bilge_radius = 0 }"), &case(&sharp)).unwrap();
        let e = check_record(&record("{ hull.bilge_radius = 0.5 }"), &case(&sharp)).unwrap_err();
        assert!(
            format!("{e}").contains("the case has hull.bilge_radius = 0"),
            "{e}"
        );
    }
}
