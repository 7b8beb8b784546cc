//! The coefficient table: one row per (forced mode r, force mode s, ω), written to and
//! read from `coefficients.csv` with the columns
//! `mode_r,mode_s,omega,added_mass,damping,added_mass_spread,damping_spread,past_reflections`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::CouplingError;

/// A_rs and B_rs at one frequency: force in mode s per unit acceleration (velocity) of
/// mode r, with the spread (max − min) over the analysis windows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coefficient {
    /// Forced (motion) mode r.
    pub mode_r: String,
    /// Force (projection) mode s.
    pub mode_s: String,
    /// Frequency (rad/s).
    pub omega: f64,
    /// Added mass A_rs.
    pub added_mass: f64,
    /// Damping B_rs.
    pub damping: f64,
    /// Spread of A_rs over the windows.
    pub added_mass_spread: f64,
    /// Spread of B_rs over the windows.
    pub damping_spread: f64,
    /// The analysis window reaches past the return of waves reflected from the tank's
    /// far walls (a frequency run in a knowingly short tank, as the paper's Table 2 at
    /// ω ≤ 0.4 rad/s): the value is not a free-surface radiation coefficient alone.
    #[serde(default)]
    pub past_reflections: bool,
}

/// The scale of a coupling between modes r and s, √(|X_rr X_ss|) of the diagonal
/// terms `rr` and `ss`, for the coefficient `x` picks (added mass or damping): what
/// the pair checks and the reference comparison measure couplings against.
pub(crate) fn diagonal_scale(
    rr: &Coefficient,
    ss: &Coefficient,
    x: fn(&Coefficient) -> f64,
) -> f64 {
    (x(rr) * x(ss)).abs().sqrt()
}

/// Writes a table.
pub fn write_csv(path: &Path, rows: &[Coefficient]) -> Result<(), CouplingError> {
    write_rows(path, None, rows)
}

/// Writes `rows` as CSV, a row each, under `header` where given (then written even
/// for no rows) and otherwise under the header serde derives from the first row.
pub(crate) fn write_rows<T: Serialize>(
    path: &Path,
    header: Option<&[&str]>,
    rows: &[T],
) -> Result<(), CouplingError> {
    let io = |e: csv::Error| CouplingError::Io(format!("{}: {e}", path.display()));
    let mut w = csv::WriterBuilder::new()
        .has_headers(header.is_none())
        .from_path(path)
        .map_err(io)?;
    if let Some(header) = header {
        w.write_record(header).map_err(io)?;
    }
    for r in rows {
        w.serialize(r).map_err(io)?;
    }
    w.flush()
        .map_err(|e| CouplingError::Io(format!("{}: {e}", path.display())))
}

/// Reads a table of the same columns (extra columns are ignored; the spreads and
/// `past_reflections` may be missing, as in a potential-flow reference).
pub fn read_csv(path: &Path) -> Result<Vec<Coefficient>, CouplingError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CouplingError::Io(format!("{}: {e}", path.display())))?;
    Ok(parse_csv(&text, &path.display().to_string())?
        .into_iter()
        .map(|r| r.coefficient)
        .collect())
}

/// A row of a reference table: the coefficients and, where the table has a `depth`
/// column, the water depth they were computed in (m; `inf` for deep water).
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceRow {
    /// The coefficients.
    pub coefficient: Coefficient,
    /// The row's water depth, if the table gives one.
    pub depth: Option<f64>,
}

/// Parses the text of a table (`source` names it in errors): the columns of
/// [`read_csv`], and an optional `depth` column for a table computed in several depths
/// (the paper's Table 2 changes the depth with the frequency).
pub fn parse_csv(text: &str, source: &str) -> Result<Vec<ReferenceRow>, CouplingError> {
    #[derive(Deserialize)]
    struct Row {
        mode_r: String,
        mode_s: String,
        omega: f64,
        added_mass: f64,
        damping: f64,
        #[serde(default)]
        added_mass_spread: Option<f64>,
        #[serde(default)]
        damping_spread: Option<f64>,
        #[serde(default)]
        past_reflections: Option<bool>,
        #[serde(default)]
        depth: Option<f64>,
    }
    // lines starting with # are comments (the source of the reference values)
    let mut r = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    r.deserialize::<Row>()
        .enumerate()
        .map(|(i, row)| {
            let row = row.map_err(|e| CouplingError::Io(format!("{source} row {}: {e}", i + 1)))?;
            if let Some(d) = row.depth
                && (d.is_nan() || d <= 0.0)
            {
                return Err(CouplingError::Io(format!(
                    "{source} row {}: depth = {d}: it must be a depth in metres, or inf for deep water",
                    i + 1
                )));
            }
            Ok(ReferenceRow {
                coefficient: Coefficient {
                    mode_r: row.mode_r,
                    mode_s: row.mode_s,
                    omega: row.omega,
                    added_mass: row.added_mass,
                    damping: row.damping,
                    added_mass_spread: row.added_mass_spread.unwrap_or(0.0),
                    damping_spread: row.damping_spread.unwrap_or(0.0),
                    past_reflections: row.past_reflections.unwrap_or(false),
                },
                depth: row.depth,
            })
        })
        .collect()
}
