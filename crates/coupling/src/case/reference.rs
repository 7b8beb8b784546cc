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

use super::errors::{Context, Result, bail};
use crate::Coefficient;
use crate::table::ReferenceRow;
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
    /// NetCDF-3 dataset in Capytaine's layout (Capytaine's own, or another sweep's
    /// `coefficients.nc`), relative to the case file.
    pub netcdf: Option<PathBuf>,
    /// The reference's name in the plots' legends (its source, e.g. "Capytaine, 4 000
    /// panels") [the file's name].
    pub label: Option<String>,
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

/// Where a reference's depth was read, for the messages of the depth check.
#[derive(Debug, Clone, Copy, PartialEq)]
enum DepthSource {
    /// `radiation.depth` on the record line: the whole table.
    Record,
    /// The `depth` column of the rows at this ω.
    Rows(f64),
    /// A NetCDF dataset's `water_depth` at this ω.
    Dataset(f64),
    /// A NetCDF dataset's scalar `water_depth`: the whole table.
    DatasetScalar,
}

impl DepthSource {
    /// "it was" / "its rows at ω = … were", and where the reader finds the value.
    fn describe(self, depth: ReferenceDepth) -> (String, String) {
        let inf = if depth == ReferenceDepth::Deep {
            " = inf"
        } else {
            ""
        };
        match self {
            DepthSource::Record => (
                "it was".to_string(),
                format!("radiation.depth{inf} on its `{RECORD_PREFIX}` line"),
            ),
            DepthSource::DatasetScalar => (
                "it was".to_string(),
                format!("water_depth{inf} in the dataset"),
            ),
            DepthSource::Dataset(w) => (
                format!("its coefficients at ω = {w} were"),
                format!("water_depth{inf} in the dataset"),
            ),
            DepthSource::Rows(w) => (
                format!("its rows at ω = {w} were"),
                format!(
                    "{}their depth column",
                    if inf.is_empty() { "" } else { "inf in " }
                ),
            ),
        }
    }
}

impl ReferenceDepth {
    /// From a `depth` value: `inf` is deep water.
    fn of(depth: f64) -> Self {
        if depth == f64::INFINITY {
            ReferenceDepth::Deep
        } else {
            ReferenceDepth::Finite(depth)
        }
    }

    /// Refuses a job whose depth is not the reference's: another finite depth, or, for
    /// deep water, one where tanh(kd) < [`DEEP_WATER_TANH`].
    fn check_job(&self, j: &JobDepth, gravity: f64, source: DepthSource) -> Result<()> {
        let (subject, key) = source.describe(*self);
        match *self {
            ReferenceDepth::Finite(d) => {
                if (j.depth - d).abs() > 1e-6 * d {
                    bail!(
                        "{subject} computed in water {d} m deep ({key}), but job {} runs in \
                         {} m (radiation.tank.depth, or a [[radiation.overrides]] depth)",
                        j.name,
                        j.depth
                    );
                }
            }
            ReferenceDepth::Deep => {
                let k = crate::dispersion::wave_number(j.omega, j.depth, gravity);
                let t = (k * j.depth).tanh();
                if t < DEEP_WATER_TANH {
                    // tanh(kd) = 0.99 where ω² = 0.99 g k
                    let k_deep = j.omega * j.omega / (DEEP_WATER_TANH * gravity);
                    let least = DEEP_WATER_TANH.atanh() / k_deep;
                    bail!(
                        "{subject} computed in deep water ({key}), but job {} runs in {} m, \
                         where tanh(kd) = {t:.3}: deep water needs tanh(kd) ≥ \
                         {DEEP_WATER_TANH}, a depth of at least {least:.2} m at ω = {}; \
                         deepen the tank (radiation.tank.depth, or a [[radiation.overrides]] \
                         depth for that frequency)",
                        j.name,
                        j.depth,
                        j.omega
                    );
                }
            }
        }
        Ok(())
    }
}

/// The depth the `depth` column gives the rows at `omega`, or `None` where none of them
/// has one; rows at one frequency that name two depths are refused.
fn rows_depth_at(rows: &[ReferenceRow], omega: f64) -> Result<Option<ReferenceDepth>> {
    let mut found: Option<f64> = None;
    for r in rows
        .iter()
        .filter(|r| (r.coefficient.omega - omega).abs() < 1e-9)
    {
        match (found, r.depth) {
            (None, d) => found = d,
            (Some(a), Some(b)) if a != b && (a - b).abs() > 1e-6 * a.min(b) => {
                bail!("its rows at ω = {omega} name two depths, {a} and {b} m (depth column)")
            }
            _ => {}
        }
    }
    Ok(found.map(ReferenceDepth::of))
}

/// Checks every job's depth against the reference's: the depth column of the rows at the
/// job's frequency where they have one, else the record line's `radiation.depth`.
/// Returns how many jobs were compared with a row's depth.
fn check_depths(
    rows: &[ReferenceRow],
    record: Option<ReferenceDepth>,
    jobs: &[JobDepth],
    gravity: f64,
) -> Result<usize> {
    let mut by_row = 0;
    for j in jobs {
        match rows_depth_at(rows, j.omega)? {
            Some(d) => {
                d.check_job(j, gravity, DepthSource::Rows(j.omega))?;
                by_row += 1;
            }
            None => {
                if let Some(d) = record {
                    d.check_job(j, gravity, DepthSource::Record)?;
                }
            }
        }
    }
    Ok(by_row)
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
    /// Jobs compared with the depth of its rows at their frequency (its `depth`
    /// column), and the jobs of the case.
    pub jobs_by_row_depth: (usize, usize),
}

impl ReferenceSpec {
    /// The legend entry: `label`, or "reference (<file name>)".
    pub fn label(&self, path: &Path) -> String {
        self.label.clone().unwrap_or_else(|| {
            format!(
                "reference ({})",
                path.file_name().map_or_else(
                    || path.display().to_string(),
                    |n| n.to_string_lossy().into()
                )
            )
        })
    }

    /// Reads the table, and refuses a CSV whose record line names a hull or water other
    /// than the case's, or a depth (on the record line, or in a `depth` column) other
    /// than that of one of the `jobs`. `wm` and `density` dimensionalise a WAMIT file.
    pub fn load(
        &self,
        case: &Case,
        wm: &[crate::wamit::WamitMode],
        density: f64,
        jobs: &[JobDepth],
    ) -> Result<LoadedReference> {
        let base = case.base_dir();
        match (&self.csv, &self.wamit, &self.netcdf) {
            (Some(p), None, None) => {
                let full = base.join(p);
                let gravity = case.water()?.gravity;
                let (rows, checked_keys, depth, by_row) = std::fs::read_to_string(&full)
                    .with_context(|| format!("{}", full.display()))
                    .and_then(|text| {
                        let rows = crate::table::parse_csv(&text, &full.display().to_string())?;
                        let (keys, depth) = match parse_record(&text, &full)? {
                            Some(mut record) => {
                                let depth = take_depth(&mut record)?;
                                (check_record(&record, case)?, depth)
                            }
                            None => (Vec::new(), None),
                        };
                        let by_row = check_depths(&rows, depth, jobs, gravity)?;
                        Ok((rows, keys, depth, by_row))
                    })
                    .with_context(|| format!("reference.csv = \"{}\"", p.display()))?;
                Ok(LoadedReference {
                    path: p.clone(),
                    rows: rows.into_iter().map(|r| r.coefficient).collect(),
                    checked_keys,
                    depth,
                    jobs_by_row_depth: (by_row, jobs.len()),
                })
            }
            (None, Some(p), None) => Ok(LoadedReference {
                path: p.clone(),
                rows: crate::wamit::read(&base.join(p), wm, density)
                    .with_context(|| format!("reference.wamit = \"{}\"", p.display()))?,
                checked_keys: Vec::new(),
                depth: None,
                jobs_by_row_depth: (0, jobs.len()),
            }),
            (None, None, Some(p)) => {
                let (rows, by_row) = load_dataset(&base.join(p), case, wm, jobs)
                    .with_context(|| format!("reference.netcdf = \"{}\"", p.display()))?;
                Ok(LoadedReference {
                    path: p.clone(),
                    rows,
                    checked_keys: vec!["water.density".into(), "water.gravity".into()],
                    depth: None,
                    jobs_by_row_depth: (by_row, jobs.len()),
                })
            }
            _ => bail!(
                "[reference] needs exactly one of csv = \"...\", wamit = \"...\" or netcdf = \"...\""
            ),
        }
    }
}

/// Reads a Capytaine-layout dataset, refuses one computed for another ρ, g or water
/// depth than the case's and its jobs', and returns its rows and how many jobs it gave
/// a depth for. Dofs that match none of the case's modes are named on stderr.
fn load_dataset(
    path: &Path,
    case: &Case,
    wm: &[crate::wamit::WamitMode],
    jobs: &[JobDepth],
) -> Result<(Vec<Coefficient>, usize)> {
    let read = crate::dataset::read_netcdf(path, wm)?;
    let water = case.water()?;
    for (name, its, have, case_value) in [
        ("water.density", "rho", read.density, water.density),
        ("water.gravity", "g", read.gravity, water.gravity),
    ] {
        match have {
            Some(v) if (v - case_value).abs() <= 1e-6 * case_value.abs() => {}
            Some(v) => bail!(
                "it was computed for {name} = {v} (its {its}), but the case has {name} = \
                 {case_value}: it belongs to other water"
            ),
            None => bail!(
                "it does not say its {its} (a scalar coordinate or global attribute), which \
                 must equal the case's {name}"
            ),
        }
    }
    if !read.unmatched_dofs.is_empty() {
        eprintln!(
            "note: {}: dofs {} match none of the case's modes and are not read",
            path.display(),
            read.unmatched_dofs.join(", ")
        );
    }
    let mut by_row = 0;
    for j in jobs {
        use crate::dataset::DatasetDepth;
        let (d, source) = match &read.depth {
            DatasetDepth::Unknown => continue,
            DatasetDepth::Uniform(d) => (*d, DepthSource::DatasetScalar),
            DatasetDepth::PerFrequency(depths) => {
                let Some(&(w, d)) = depths
                    .iter()
                    .find(|(w, _)| (w - j.omega).abs() <= 1e-6 * j.omega)
                else {
                    continue;
                };
                (d, DepthSource::Dataset(w))
            }
        };
        ReferenceDepth::of(d).check_job(j, water.gravity, source)?;
        by_row += 1;
    }
    Ok((read.rows, by_row))
}

/// The record line of a reference CSV's text (read from `path`) as a table of tables
/// (`hull`, `water`), or `None` where the file has none.
fn parse_record(text: &str, path: &Path) -> Result<Option<toml::Table>> {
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
        Some(h) => toml::Value::try_from(h).context("the case's [hull]")?,
        None => toml::Value::Table(toml::Table::new()),
    };
    let water = toml::Value::try_from(case.water()?).context("the case's [water]")?;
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

    fn rows(text: &str) -> Vec<ReferenceRow> {
        crate::table::parse_csv(text, "test.csv").unwrap()
    }

    #[test]
    fn a_depth_column_is_compared_with_the_jobs_at_its_rows_frequencies() {
        let g = 9.81;
        // the paper barge's table: 61.64 m at 0.6 rad/s, 30.69 m at 0.8
        let table = rows(
            "mode_r,mode_s,omega,added_mass,damping,depth\n\
             heave,heave,0.6,1.1e7,5.7e6,61.64\nheave,pitch,0.6,0,0,61.64\n\
             heave,heave,0.8,1.0e7,4.0e6,30.69\n",
        );
        assert_eq!(table[0].depth, Some(61.64));
        let jobs = [
            job(0.2, 61.64),
            job(0.6, 61.64),
            job(0.8, 30.69),
            job(2.0, 30.69),
        ];
        // 0.2 and 2.0 have no rows, so only two jobs are compared
        assert_eq!(check_depths(&table, None, &jobs, g).unwrap(), 2);
        let e = format!(
            "{}",
            check_depths(&table, None, &[job(0.6, 30.69)], g).unwrap_err()
        );
        assert!(
            e.contains("its rows at ω = 0.6 were computed in water 61.64 m deep")
                && e.contains("job heave-w0.6 runs in 30.69 m"),
            "{e}"
        );
        // the row's depth wins over the record's at its frequency; the record's holds
        // at the others
        let finite = Some(ReferenceDepth::Finite(30.69));
        assert_eq!(check_depths(&table, finite, &jobs[1..], g).unwrap(), 2);
        let e = format!(
            "{}",
            check_depths(&table, finite, &[job(2.0, 61.64)], g).unwrap_err()
        );
        assert!(e.contains("it was computed in water 30.69 m deep"), "{e}");
        // inf is deep water: 5 m is too shallow at ω = 1.8793 (the 2 m rectangle)
        let deep =
            rows("mode_r,mode_s,omega,added_mass,damping,depth\nheave,heave,1.8793,1,1,inf\n");
        assert_eq!(
            check_depths(&deep, None, &[job(1.8793, 8.0)], g).unwrap(),
            1
        );
        let e = format!(
            "{}",
            check_depths(&deep, None, &[job(1.8793, 5.0)], g).unwrap_err()
        );
        assert!(
            e.contains(
                "its rows at ω = 1.8793 were computed in deep water (inf in their depth column)"
            ),
            "{e}"
        );
        // rows at one frequency that name two depths, and a depth that is none
        let two = rows(
            "mode_r,mode_s,omega,added_mass,damping,depth\nheave,heave,0.6,1,1,61.64\nheave,pitch,0.6,1,1,30.69\n",
        );
        let e = format!(
            "{}",
            check_depths(&two, None, &[job(0.6, 61.64)], g).unwrap_err()
        );
        assert!(e.contains("name two depths, 61.64 and 30.69 m"), "{e}");
        for bad in ["-3", "0", "deep"] {
            let text = format!(
                "mode_r,mode_s,omega,added_mass,damping,depth\nheave,heave,0.6,1,1,{bad}\n"
            );
            let e = crate::table::parse_csv(&text, "test.csv").unwrap_err();
            assert!(format!("{e}").contains("test.csv row 1"), "{bad}: {e}");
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
        check_depths(&[], Some(deep), &[job(2.5057, 5.0), job(1.8793, 8.0)], g).unwrap();
        let e = format!(
            "{}",
            check_depths(&[], Some(deep), &[job(2.5057, 5.0), job(1.8793, 5.0)], g).unwrap_err()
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
        let k = crate::dispersion::wave_number(1.8793, least, g);
        assert!(((k * least).tanh() - DEEP_WATER_TANH).abs() < 1e-3, "{e}");
        // a finite depth must be the job's
        check_depths(&[], Some(finite), &[job(1.6, 15.0), job(2.0, 15.0)], g).unwrap();
        let e = format!(
            "{}",
            check_depths(&[], Some(finite), &[job(1.6, 15.0), job(2.0, 11.15)], g).unwrap_err()
        );
        assert!(
            e.contains("15 m deep") && e.contains("job heave-w2 runs in 11.15 m"),
            "{e}"
        );
    }
}
