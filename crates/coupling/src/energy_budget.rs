//! The energy budget of a forced job: the mean power the body puts into the fluid,
//! −F_r q̇_r over whole periods of the steady window, against the mean powers of the
//! scheme's dissipative terms (`fluid_sph::energy`) from the job's `energy.csv`, by term
//! and, for a section, by region (`energy_regions`); with the still tank's own powers
//! where a rest run or a settling gives them.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::CouplingError;
use crate::energy_regions::REGIONS;
use crate::fourier::whole_periods;
use crate::numeric_csv::NumericCsv;
use crate::radiation::RadiationRun;

/// energy.csv's columns of the dissipative powers that every run has written.
pub const DISSIPATION_COLUMNS: [&str; 3] = [
    "artificial_viscosity",
    "laminar_viscosity",
    "density_diffusion",
];

/// energy.csv's columns of the boundary particles' compression power (absent from runs
/// written before them).
pub const COMPRESSION_COLUMNS: [&str; 2] = ["body_compression", "wall_compression"];

/// A section run's dissipation by region (`coupling::energy_regions`): for each region
/// the viscous terms' power and the density diffusion's less its hydrostatic part.
pub const ENERGY_REGIONS_FILE: &str = "energy_regions.csv";

/// The columns of [`ENERGY_REGIONS_FILE`] after the time.
pub fn region_columns() -> Vec<String> {
    REGIONS
        .iter()
        .flat_map(|r| [format!("{r}_viscous"), format!("{r}_diffusion")])
        .collect()
}

/// energy.csv's column of the density diffusion's hydrostatic part
/// (`fluid_sph::Dissipation::density_diffusion_hydrostatic`; absent from runs written
/// before it).
pub const DIFFUSION_HYDROSTATIC_COLUMN: &str = "density_diffusion_hydrostatic";

/// The powers of energy.csv: α, laminar, diffusion, and where the file has them the
/// body's and the walls' compression.
pub type PowerMeans = (Vec<f64>, Option<Vec<f64>>);

/// Means of energy.csv's power columns over `window`; `None` where no row lies in it.
pub fn power_means(
    energy: &NumericCsv,
    window: (f64, f64),
) -> Result<Option<PowerMeans>, CouplingError> {
    let Some(means) = energy.window_means(window, &DISSIPATION_COLUMNS)? else {
        return Ok(None);
    };
    let compression = if COMPRESSION_COLUMNS.iter().all(|c| energy.has_column(c)) {
        energy.window_means(window, &COMPRESSION_COLUMNS)?
    } else {
        None
    };
    Ok(Some((means, compression)))
}

/// The error of an `energy.csv` (at `path`, or in the folder) with no row in the window.
fn no_rows(path: &Path) -> CouplingError {
    CouplingError::Analysis(format!(
        "{}: no energy rows in the steady window",
        path.display()
    ))
}

/// Mean powers over the steady window, whole body (per metre for a slab): what the
/// forced body puts into the fluid and what the scheme's dissipative terms take out
/// (see `fluid_sph::energy`). Their ratio says how much of the measured damping is the
/// scheme's own dissipation rather than radiated waves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnergyBudget {
    /// Mean of −F_r q̇_r, the forced mode's power on the fluid (W).
    pub body_power: f64,
    /// Mean power taken by the artificial viscosity (W).
    pub artificial_viscosity: f64,
    /// Mean power taken by the laminar viscosity (W).
    pub laminar_viscosity: f64,
    /// Mean power taken by density diffusion (W).
    pub density_diffusion: f64,
    /// The part of `density_diffusion` the still water's hydrostatic pressure makes
    /// (`fluid_sph::Dissipation::density_diffusion_hydrostatic`), not a loss of the
    /// motion's energy; the rest is what the diffusion takes from the motion's pressure
    /// field (absent in older runs).
    #[serde(default)]
    pub density_diffusion_hydrostatic: Option<f64>,
    /// A section run's mean powers by region (`coupling::energy_regions::REGIONS`, in
    /// order): (viscous terms, density diffusion less its hydrostatic part) in each (W;
    /// absent for a barge and in older runs).
    #[serde(default)]
    pub regions: Option<Vec<(f64, f64)>>,
    /// The same total dissipation in the still tank before the motion starts (mean over
    /// the last settling period; absent without settling): the scheme's background.
    pub at_rest: Option<f64>,
    /// Mean power into the body particles' own compression
    /// (`fluid_sph::Dissipation::body_compression`; absent in older runs).
    #[serde(default)]
    pub body_compression: Option<f64>,
    /// The same for the wall particles.
    #[serde(default)]
    pub wall_compression: Option<f64>,
    /// With `radiation.rest_run`: the same tank with the body at rest over the same
    /// window, whose powers are the scheme's background in that tank (the still tank's
    /// particle noise, and at h = 2 dx a density-diffusion line of some −300 W/m that
    /// has nothing to do with the motion); the motion's share of each term is the
    /// difference.
    #[serde(default)]
    pub body_at_rest: Option<RestPowers>,
}

/// The dissipative powers (W) of the body-at-rest run over a forced run's steady window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RestPowers {
    /// Artificial viscosity.
    pub artificial_viscosity: f64,
    /// Laminar viscosity.
    pub laminar_viscosity: f64,
    /// Density diffusion.
    pub density_diffusion: f64,
    /// The body particles' compression (absent from rest runs before it was written).
    pub body_compression: Option<f64>,
    /// The wall particles' compression (the same).
    pub wall_compression: Option<f64>,
}

/// The mean power −F_r q̇_r the forced mode puts into the fluid over samples
/// (t, q̇_r, F_r) spanning whole periods, by the trapezoidal rule, less the samples'
/// mean force: a constant force (the buoyancy) does no work over whole periods, but the
/// window's ends fall between samples, and F̄ Δq over that last step is about 1 % of the
/// default case's power. None for fewer than two samples or no time between them.
pub fn mean_body_power(samples: &[(f64, f64, f64)]) -> Option<f64> {
    let (first, last) = (samples.first()?, samples.last()?);
    let span = last.0 - first.0;
    if span.is_nan() || span <= 0.0 {
        return None;
    }
    let mean_force = samples.iter().map(|s| s.2).sum::<f64>() / samples.len() as f64;
    let power = |s: &(f64, f64, f64)| -(s.2 - mean_force) * s.1;
    let work: f64 = samples
        .windows(2)
        .map(|w| 0.5 * (power(&w[0]) + power(&w[1])) * (w[1].0 - w[0].0))
        .sum();
    Some(work / span)
}

/// The energy budget of a finished job from its `forces.csv` (whose column of the
/// forced mode's force is `forced`) and its `energy.csv`.
pub fn energy_budget(
    run: &RadiationRun,
    dir: &Path,
    forces: &NumericCsv,
    forced: &str,
    rest_dir: Option<&Path>,
) -> Result<EnergyBudget, CouplingError> {
    let energy = NumericCsv::read(&dir.join("energy.csv"))?;
    let period = run.job.period();
    // over whole periods: over a part period the buoyancy times the displacement since
    // the window opened would count as work
    let window = whole_periods(run.steady.0, run.steady.1, period).ok_or_else(|| {
        CouplingError::Analysis(format!(
            "{}: the steady window is shorter than a period",
            dir.display()
        ))
    })?;
    let (time, qdot, force) = (
        forces.column("time")?,
        forces.column("qdot")?,
        forces.column(forced)?,
    );
    let inside = forces.rows_within(window)?;
    let samples: Vec<(f64, f64, f64)> = inside
        .iter()
        .map(|&k| (time[k], qdot[k], force[k]))
        .collect();
    let body_power = mean_body_power(&samples).ok_or_else(|| {
        CouplingError::Analysis(format!("{}: no rows in the steady window", dir.display()))
    })?;
    let (means, compression) = power_means(&energy, window)?.ok_or_else(|| no_rows(dir))?;
    let region_file = dir.join(ENERGY_REGIONS_FILE);
    let regions = if region_file.exists() {
        let columns = region_columns();
        let names: Vec<&str> = columns.iter().map(String::as_str).collect();
        NumericCsv::read(&region_file)?
            .window_means(window, &names)?
            .map(|m| m.chunks(2).map(|c| (c[0], c[1])).collect())
    } else {
        None
    };
    let diffusion_hydrostatic = if energy.has_column(DIFFUSION_HYDROSTATIC_COLUMN) {
        energy
            .window_means(window, &[DIFFUSION_HYDROSTATIC_COLUMN])?
            .map(|m| m[0])
    } else {
        None
    };
    let body_at_rest = match rest_dir.map(|d| d.join("energy.csv")) {
        Some(path) if path.exists() => {
            let (m, c) =
                power_means(&NumericCsv::read(&path)?, window)?.ok_or_else(|| no_rows(&path))?;
            Some(RestPowers {
                artificial_viscosity: m[0],
                laminar_viscosity: m[1],
                density_diffusion: m[2],
                body_compression: c.as_ref().map(|c| c[0]),
                wall_compression: c.as_ref().map(|c| c[1]),
            })
        }
        _ => None,
    };
    let start = run.motion.start;
    let at_rest = if start >= period {
        energy
            .window_means((start - period, start), &DISSIPATION_COLUMNS)?
            .map(|m| m.iter().sum())
    } else {
        None
    };
    Ok(EnergyBudget {
        body_power,
        artificial_viscosity: means[0],
        laminar_viscosity: means[1],
        density_diffusion: means[2],
        density_diffusion_hydrostatic: diffusion_hydrostatic,
        regions,
        at_rest,
        body_compression: compression.as_ref().map(|c| c[0]),
        wall_compression: compression.as_ref().map(|c| c[1]),
        body_at_rest,
    })
}

#[cfg(test)]
mod tests {
    use super::mean_body_power;

    /// A force F = F₀ − B q̇ − C q on q = a sin ωt takes ½ B ω² a² from the body over
    /// whole periods, whatever the buoyancy F₀ and the restoring C; none from fewer
    /// than two samples.
    #[test]
    fn the_body_power_is_the_damping_force_work() {
        let (a, w, b, c, f0) = (0.1, 2.0, 300.0, 5000.0, 2.0e4);
        let period = 2.0 * std::f64::consts::PI / w;
        let n = 4000;
        let samples: Vec<(f64, f64, f64)> = (0..=n)
            .map(|k| {
                let t = 3.0 * period * k as f64 / n as f64;
                let (q, qdot) = (a * (w * t).sin(), a * w * (w * t).cos());
                (t, qdot, f0 - b * qdot - c * q)
            })
            .collect();
        let p = mean_body_power(&samples).unwrap();
        let expected = 0.5 * b * w * w * a * a;
        assert!((p / expected - 1.0).abs() < 1e-4, "{p} against {expected}");
        // a force in phase with the motion only (no damping) does no work
        let elastic: Vec<(f64, f64, f64)> = samples
            .iter()
            .map(|&(t, qdot, _)| (t, qdot, f0 - c * a * (w * t).sin()))
            .collect();
        assert!(mean_body_power(&elastic).unwrap().abs() < 1e-4 * expected);
        assert_eq!(mean_body_power(&samples[..1]), None);
    }
}
