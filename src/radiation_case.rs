//! A radiation case assembled from the case file (`coupling::radiation_case`): hull,
//! modes (from the beam model, or heave alone for a 2-D section), the SPH scheme with
//! the water's density and gravity, and the sweep; and the job a command line names.

use anyhow::{Context, Result, bail};

use crate::case::Case;
use crate::dry_modes::analyse;
use coupling::Job;
pub use coupling::radiation_case::RadiationCase;
use modes::{DisplacementModel, Mode};

/// Assembles the case's radiation case; fails naming the missing or bad table.
pub fn from_case(case: &Case) -> Result<RadiationCase> {
    let spec = case.radiation.clone().context(
        "the case has no [radiation] table (modes, frequencies, amplitude, [radiation.tank])",
    )?;
    let water = case.water()?;
    let scheme = coupling::section_space::settle_dimensions(
        case.scheme_with_water()?,
        spec.section_layers.is_some(),
        "radiation.section_layers",
    )?;
    let (modes, kinematics) = if spec.section_layers.is_some() {
        if spec.modes.iter().any(|m| m != "heave") {
            bail!(
                "radiation.modes: a 2-D section run (radiation.section_layers) forces heave only"
            );
        }
        (vec![Mode::heave(1.0)], DisplacementModel::Vertical)
    } else {
        let cm = analyse(case)?;
        let spec_modes = case.modes()?;
        (cm.driving_modes().to_vec(), spec_modes.displacement_model())
    };
    let names: Vec<String> = modes.iter().map(|m| m.name.clone()).collect();
    spec.validate(&names).map_err(anyhow::Error::from)?;
    let hull = case.box_hull()?;
    coupling::geometry::validate_design(&spec.tank, &hull).map_err(anyhow::Error::from)?;
    Ok(RadiationCase {
        spec,
        hull,
        scheme,
        modes,
        kinematics,
        density: water.density,
        name: case.stem(),
        force_memory: case.force_memory,
        settings: case.settings.iter().map(|s| s.to_string()).collect(),
    })
}

/// The job forcing `mode` at `omega`, which must be one of the sweep's.
pub fn job(rc: &RadiationCase, mode: &str, omega: f64) -> Result<Job> {
    if !rc.spec.modes.iter().any(|m| m == mode) {
        bail!(
            "--mode {mode}: not one of radiation.modes ({})",
            rc.spec.modes.join(", ")
        );
    }
    if !rc.spec.frequencies.iter().any(|w| (w - omega).abs() < 1e-9) {
        bail!(
            "--omega {omega}: not one of radiation.frequencies ({})",
            rc.spec
                .frequencies
                .iter()
                .map(|w| w.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(rc.spec.job(mode, omega))
}
