//! A radiation case as the jobs need it: the sweep, the hull, the modes that move the
//! body and receive the projected force, and the SPH scheme with the water's density
//! and gravity; assembled from a case file ([`from_case`]), laid out here job by job.

use fluid_sph::SchemeSpec;
use modes::{DisplacementModel, Mode};

use crate::CouplingError;
use crate::case::{Case, Context, bail};
use crate::dry_modes::analyse;
use crate::geometry::BoxHull;
use crate::radiation::{Job, RadiationRun, RadiationSpec};

/// Everything a radiation job needs.
#[derive(Debug, Clone)]
pub struct RadiationCase {
    /// The sweep.
    pub spec: RadiationSpec,
    /// The hull.
    pub hull: BoxHull,
    /// Scheme, with ρ₀ and g from `[water]`.
    pub scheme: SchemeSpec,
    /// The modes that move the body and receive the projected force.
    pub modes: Vec<Mode>,
    /// Kinematics of the modes.
    pub kinematics: DisplacementModel,
    /// Water density.
    pub density: f64,
    /// Name of the case.
    pub name: String,
    /// `--force`: jobs larger than the machine's available memory are not refused.
    pub force_memory: bool,
    /// The case's command-line changes as `--set` takes them (`fluid.dx=0.125`), which
    /// a parallel sweep passes on to its jobs.
    pub settings: Vec<String>,
}

impl RadiationCase {
    /// The jobs of the sweep.
    pub fn jobs(&self) -> Vec<Job> {
        self.spec.jobs()
    }

    /// Lays out a job.
    pub fn run_for(&self, job: &Job) -> Result<RadiationRun, CouplingError> {
        RadiationRun::new(
            job,
            &self.hull,
            &self.modes,
            &self.scheme,
            self.spec.section_layers,
        )
    }
}

/// Assembles the case's radiation case; fails naming the missing or bad table.
pub fn from_case(case: &Case) -> Result<RadiationCase, CouplingError> {
    let spec = case.radiation.clone().context(
        "the case has no [radiation] table (modes, frequencies, amplitude, [radiation.tank])",
    )?;
    let water = case.water()?;
    let scheme = crate::section_space::settle_dimensions(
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
    spec.validate(&names)?;
    let hull = case.box_hull()?;
    crate::geometry::validate_design(&spec.tank, &hull)?;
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
pub fn job(rc: &RadiationCase, mode: &str, omega: f64) -> Result<Job, CouplingError> {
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

/// Radiation cases for the library's tests.
#[cfg(test)]
pub(crate) mod test_cases {
    use super::*;
    use crate::geometry::SectionShape;

    /// The default case's heaving rectangle (B/T = 2, native 2-D, mDBC at h = 2 dx) at
    /// ω' = 0.8 and spacing `dx`, with wave probes at `probes` wavelengths and
    /// amplitude `amplitude`.
    pub(crate) fn rectangle(dx: f64, amplitude: f64, probes: &[f64]) -> RadiationCase {
        let spec: RadiationSpec = serde_json::from_value(serde_json::json!({
            "modes": ["heave"],
            "frequencies": [2.5057],
            "amplitude": amplitude,
            "periods": 8,
            "section_layers": 1,
            "wave_probes": probes,
            "tank": {
                "depth": 5.0,
                "wave_zone_wavelengths": 2.0,
                "damping_zone_wavelengths": 1.0,
                "half": false,
                "layers": 4
            }
        }))
        .expect("the default case's [radiation]");
        let scheme = fluid_sph::SchemeSpec {
            dimensions: Some(fluid_sph::Dimensions::Two),
            h_coefficient: 2.0,
            boundary: fluid_sph::BoundaryModel::Mdbc,
            alpha: 0.0,
            shifting: Some(2.0),
            ..fluid_sph::SchemeSpec::with_dx(dx)
        };
        RadiationCase {
            spec,
            hull: BoxHull {
                length: 1.0,
                breadth: 2.0,
                depth: 2.0,
                draft: 1.0,
                section: SectionShape::Box,
                bilge_radius: 0.0,
            },
            scheme,
            modes: vec![Mode::heave(1.0)],
            kinematics: DisplacementModel::Vertical,
            density: 1000.0,
            name: "default".into(),
            force_memory: false,
            settings: vec![],
        }
    }
}
