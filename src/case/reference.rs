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
//!
//! The record may also name the water depth it was computed in, `radiation.depth`: a
//! number, or `inf` for deep water. A depth is a job's, not the case's (an override may
//! change it per frequency), so every job is checked: a finite one must equal the job's
//! depth, and deep water needs a depth in which the job's wave is a deep-water one
//! ([`DEEP_WATER_TANH`]).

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

/// Waves count as deep-water ones where tanh(kd) is at least this: their speed is then
/// within 0.5 % of deep water's, and d ≥ atanh(0.99)/k ≈ 0.42 λ.
pub const DEEP_WATER_TANH: f64 = 0.99;

/// The water depth a reference was computed in (its record's `radiation.depth`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReferenceDepth {
    /// Deep water (`inf`).
    Deep,
    /// Water of this depth (m).
    Finite(f64),
}

/// A job's frequency and water depth, for the check of a reference's depth.
#[derive(Debug, Clone, PartialEq)]
pub struct JobDepth {
    /// The job's name (its folder).
    pub name: String,
    /// ω (rad/s).
    pub omega: f64,
    /// Its tank's water depth (m).
    pub depth: f64,
}

impl ReferenceDepth {
    /// Refuses the first job whose depth is not the reference's: another finite depth,
    /// or, for deep water, one where tanh(kd) < [`DEEP_WATER_TANH`].
    pub fn check(&self, jobs: &[JobDepth], gravity: f64) -> Result<()> {
        for j in jobs {
            match *self {
                ReferenceDepth::Finite(d) => {
                    if (j.depth - d).abs() > 1e-6 * d {
                        bail!(
                            "it was computed in water {d} m deep (radiation.depth on its \
                             `{RECORD_PREFIX}` line), but job {} runs in {} m \
                             (radiation.tank.depth, or a [[radiation.overrides]] depth)",
                            j.name,
                            j.depth
                        );
                    }
                }
                ReferenceDepth::Deep => {
                    let k = coupling::dispersion::wave_number(j.omega, j.depth, gravity);
                    let t = (k * j.depth).tanh();
                    if t < DEEP_WATER_TANH {
                        // tanh(kd) = 0.99 where ω² = 0.99 g k
                        let k_deep = j.omega * j.omega / (DEEP_WATER_TANH * gravity);
                        let least = DEEP_WATER_TANH.atanh() / k_deep;
                        bail!(
                            "it was computed in deep water (radiation.depth = inf on its \
                             `{RECORD_PREFIX}` line), but job {} runs in {} m, where \
                             tanh(kd) = {t:.3}: deep water needs tanh(kd) ≥ {DEEP_WATER_TANH}, \
                             a depth of at least {least:.2} m at ω = {}; deepen the tank \
                             (radiation.tank.depth, or a [[radiation.overrides]] depth for \
                             that frequency)",
                            j.name,
                            j.depth,
                            j.omega
                        );
                    }
                }
            }
        }
        Ok(())
    }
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
    /// The depth its record line names, which every job's matches (none without).
    pub depth: Option<ReferenceDepth>,
}

impl ReferenceSpec {
    /// Reads the table, and refuses a CSV whose record line names a hull or water other
    /// than the case's, or a depth other than that of one of the `jobs`. `wm` and
    /// `density` dimensionalise a WAMIT file.
    pub fn load(
        &self,
        case: &Case,
        wm: &[coupling::wamit::WamitMode],
        density: f64,
        jobs: &[JobDepth],
    ) -> Result<LoadedReference> {
        let base = case.base_dir();
        match (&self.csv, &self.wamit) {
            (Some(p), None) => {
                let full = base.join(p);
                let rows = coupling::table::read_csv(&full)
                    .with_context(|| format!("reference.csv = \"{}\"", p.display()))?;
                let gravity = case.water.clone().unwrap_or_default().gravity;
                let (checked_keys, depth) = read_record(&full)
                    .and_then(|record| match record {
                        Some(mut record) => {
                            let depth = take_depth(&mut record)?;
                            if let Some(d) = &depth {
                                d.check(jobs, gravity)?;
                            }
                            Ok((check_record(&record, case)?, depth))
                        }
                        None => Ok((Vec::new(), None)),
                    })
                    .with_context(|| format!("reference.csv = \"{}\"", p.display()))?;
                Ok(LoadedReference {
                    path: p.clone(),
                    rows,
                    checked_keys,
                    depth,
                })
            }
            (None, Some(p)) => Ok(LoadedReference {
                path: p.clone(),
                rows: coupling::wamit::read(&base.join(p), wm, density)
                    .with_context(|| format!("reference.wamit = \"{}\"", p.display()))?,
                checked_keys: Vec::new(),
                depth: None,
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

/// Takes `radiation.depth` out of `record` (the only key of `radiation` it may name).
fn take_depth(record: &mut toml::Table) -> Result<Option<ReferenceDepth>> {
    let Some(radiation) = record.remove("radiation") else {
        return Ok(None);
    };
    let mut entries = match radiation {
        toml::Value::Table(t) => t,
        other => bail!(
            "its `{RECORD_PREFIX}` line has radiation = {other}: name the depth, as radiation.depth = 15.0 (or inf)"
        ),
    };
    let depth = entries.remove("depth");
    if let Some(key) = entries.keys().next() {
        bail!(
            "its `{RECORD_PREFIX}` line names radiation.{key}; of [radiation] it may name only depth"
        );
    }
    match depth.as_ref().and_then(number) {
        Some(d) if d == f64::INFINITY => Ok(Some(ReferenceDepth::Deep)),
        Some(d) if d.is_finite() && d > 0.0 => Ok(Some(ReferenceDepth::Finite(d))),
        _ => bail!(
            "its `{RECORD_PREFIX}` line has radiation.depth = {}: it must be a depth in metres, or inf for deep water",
            depth.map_or("nothing".to_string(), |d| d.to_string())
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
                "its `{RECORD_PREFIX}` line names [{other}]; it may name keys of [hull] and [water], and radiation.depth"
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

    fn job(omega: f64, depth: f64) -> JobDepth {
        JobDepth {
            name: format!("heave-w{omega}"),
            omega,
            depth,
        }
    }

    #[test]
    fn a_record_s_depth_is_read_and_every_job_s_compared_with_it() {
        let mut r = record("{ hull.breadth = 2.0, radiation.depth = inf }");
        assert_eq!(take_depth(&mut r).unwrap(), Some(ReferenceDepth::Deep));
        // what is left is the hull's, compared as before
        assert_eq!(check_record(&r, &case(HULL)).unwrap(), ["hull.breadth"]);
        let mut r = record("{ radiation.depth = 15 }");
        let finite = take_depth(&mut r).unwrap().unwrap();
        assert_eq!(finite, ReferenceDepth::Finite(15.0));
        assert_eq!(
            take_depth(&mut record("{ hull.draft = 1.0 }")).unwrap(),
            None
        );
        for (rec, why) in [
            ("{ radiation.depth = \"deep\" }", "or inf for deep water"),
            ("{ radiation.depth = -3.0 }", "a depth in metres"),
            ("{ radiation.modes = 1 }", "only depth"),
        ] {
            let e = take_depth(&mut record(rec)).unwrap_err();
            assert!(format!("{e}").contains(why), "{rec}: {e}");
        }
        // deep water: ω' = 0.6 of the 2 m rectangle (λ = 17.4 m) in 8 m, tanh kd 0.994,
        // passes, in 5 m (0.95) it is refused, naming the job and the depth it needs
        let g = 9.81;
        let deep = ReferenceDepth::Deep;
        deep.check(&[job(2.5057, 5.0), job(1.8793, 8.0)], g)
            .unwrap();
        let e = format!(
            "{}",
            deep.check(&[job(2.5057, 5.0), job(1.8793, 5.0)], g)
                .unwrap_err()
        );
        assert!(e.contains("job heave-w1.8793 runs in 5 m"), "{e}");
        // the least depth, where tanh kd = 0.99 exactly
        let least: f64 = e
            .split("a depth of at least ")
            .nth(1)
            .and_then(|t| t.split(' ').next())
            .unwrap()
            .parse()
            .unwrap();
        let k = coupling::dispersion::wave_number(1.8793, least, g);
        assert!(((k * least).tanh() - DEEP_WATER_TANH).abs() < 1e-3, "{e}");
        // a finite depth must be the job's
        finite.check(&[job(1.6, 15.0), job(2.0, 15.0)], g).unwrap();
        let e = format!(
            "{}",
            finite
                .check(&[job(1.6, 15.0), job(2.0, 11.15)], g)
                .unwrap_err()
        );
        assert!(
            e.contains("15 m deep") && e.contains("job heave-w2 runs in 11.15 m"),
            "{e}"
        );
    }
}
