//! Export to and import from the WAMIT `.1` format (added mass and damping), which
//! potential-flow codes such as WAMIT and Capytaine write and many tools read.
//!
//! Each line is `PER I J Ā_IJ B̄_IJ` with the period PER = 2π/ω (s), I the force mode
//! and J the motion mode, Ā = A/(ρ L^k) and B̄ = B/(ρ L^k ω), here with the length
//! scale ULEN = 1 m, so Ā = A/ρ and B̄ = B/(ρ ω) for every mode. Mode indices: heave 3,
//! pitch 5 (per radian: the pitch mode is converted by its slope), and the elastic modes
//! as WAMIT generalised modes 7, 8, ... in the case's order (in the case's own
//! normalisation). Note the order: WAMIT's A_IJ is our A_rs with I = s, J = r.

use std::fmt::Write as _;
use std::path::Path;

use crate::CouplingError;
use crate::table::Coefficient;

/// A mode's place in a `.1` file.
#[derive(Debug, Clone, PartialEq)]
pub struct WamitMode {
    /// Our name.
    pub name: String,
    /// WAMIT index.
    pub index: u32,
    /// Factor from our coordinate to WAMIT's: q_ours = factor × q_wamit (1 for heave and
    /// generalised modes; the pitch mode's slope inverse, L − pivot for bow
    /// normalisation, since θ = slope · q).
    pub factor: f64,
}

/// The WAMIT indices of a case's modes: heave 3, pitch 5, the rest 7, 8, ... in order.
/// `pitch_slope` is the rotation per unit pitch coordinate (1/(L − pivot) at the bow).
pub fn wamit_modes(names: &[String], pitch_slope: f64) -> Vec<WamitMode> {
    let mut next = 7;
    names
        .iter()
        .map(|n| {
            let (index, factor) = match n.as_str() {
                "heave" => (3, 1.0),
                "pitch" => (5, 1.0 / pitch_slope),
                _ => {
                    next += 1;
                    (next - 1, 1.0)
                }
            };
            WamitMode {
                name: n.clone(),
                index,
                factor,
            }
        })
        .collect()
}

/// Writes rows as a `.1` file.
pub fn write(
    path: &Path,
    rows: &[Coefficient],
    modes: &[WamitMode],
    density: f64,
) -> Result<(), CouplingError> {
    let find = |n: &str| modes.iter().find(|m| m.name == n);
    let mut sorted: Vec<&Coefficient> = rows.iter().collect();
    sorted.sort_by(|a, b| b.omega.total_cmp(&a.omega)); // ascending period
    let mut out = String::new();
    for r in sorted {
        let (Some(i), Some(j)) = (find(&r.mode_s), find(&r.mode_r)) else {
            continue;
        };
        // A_ours(r,s) relates q_ours: A_wamit = A_ours · (q_ours/q_wamit)_s (q_ours/q_wamit)_r
        let f = i.factor * j.factor;
        let per = 2.0 * std::f64::consts::PI / r.omega;
        writeln!(
            out,
            "{per:14.6E} {:5} {:5} {:14.6E} {:14.6E}",
            i.index,
            j.index,
            r.added_mass * f / density,
            r.damping * f / (density * r.omega)
        )
        .expect("write to string");
    }
    std::fs::write(path, out).map_err(|e| CouplingError::Io(format!("{}: {e}", path.display())))
}

/// Reads a `.1` file back into rows for the given modes (lines of other indices and
/// the zero- and infinite-frequency lines, PER ≤ 0, are skipped).
pub fn read(
    path: &Path,
    modes: &[WamitMode],
    density: f64,
) -> Result<Vec<Coefficient>, CouplingError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CouplingError::Io(format!("{}: {e}", path.display())))?;
    let find = |k: u32| modes.iter().find(|m| m.index == k);
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.is_empty() {
            continue;
        }
        if f.len() < 5 {
            return Err(CouplingError::Io(format!(
                "{} line {}: expected `PER I J A B`",
                path.display(),
                n + 1
            )));
        }
        let num = |s: &str| -> Result<f64, CouplingError> {
            s.parse::<f64>().map_err(|_| {
                CouplingError::Io(format!(
                    "{} line {}: `{s}` is not a number",
                    path.display(),
                    n + 1
                ))
            })
        };
        let per = num(f[0])?;
        let (i, j) = (num(f[1])? as u32, num(f[2])? as u32);
        if per <= 0.0 {
            continue;
        }
        let (Some(mi), Some(mj)) = (find(i), find(j)) else {
            continue;
        };
        let omega = 2.0 * std::f64::consts::PI / per;
        let fac = mi.factor * mj.factor;
        rows.push(Coefficient {
            mode_r: mj.name.clone(),
            mode_s: mi.name.clone(),
            omega,
            added_mass: num(f[3])? * density / fac,
            damping: num(f[4])? * density * omega / fac,
            added_mass_spread: 0.0,
            damping_spread: 0.0,
            past_reflections: false,
        });
    }
    Ok(rows)
}
