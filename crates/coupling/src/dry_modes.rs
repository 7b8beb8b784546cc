//! The dry-mode analysis of a case: beam modes, their polynomial fits, generalised
//! matrices and the hydrostatic restoring matrix, as reported by `hydroelastic modes`
//! and used by the radiation and coupled runs.

use crate::case::{Context, Result, case_error};
use nalgebra::DMatrix;
use serde::Serialize;

use crate::case::{Case, ShapeSource};
use beam::{BeamModel, dry_modes};
use modes::{Mode, ModeKind, Normalisation, Shape, fit_polynomial};

/// Degrees whose fit errors are reported for every mode.
pub const REPORTED_DEGREES: std::ops::RangeInclusive<usize> = 4..=12;

/// Fit of one degree.
#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    /// Polynomial degree.
    pub degree: usize,
    /// max |fit − shape| over the girder (in the mode's normalisation).
    pub max_error: f64,
    /// The same relative to the bow displacement.
    pub max_error_relative_to_bow: f64,
    /// Coefficients a_j of Σ a_j x^j, x in metres from the stern, lowest first.
    pub coefficients_x_metres: Vec<f64>,
}

/// One mode in the report.
#[derive(Debug, Clone, Serialize)]
pub struct ModeReport {
    /// Name (heave, pitch, 2VB, ...).
    pub name: String,
    /// Rigid or elastic.
    pub kind: ModeKind,
    /// Natural frequency (rad/s).
    pub omega: f64,
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Node positions from the stern (m).
    pub nodes: Vec<f64>,
    /// Generalised mass in the chosen normalisation.
    pub generalised_mass: f64,
    /// Generalised stiffness in the chosen normalisation.
    pub generalised_stiffness: f64,
    /// The fit of the chosen degree.
    pub fit: FitReport,
    /// Fit error by degree (4 to 12), without coefficients.
    pub fit_error_by_degree: Vec<(usize, f64)>,
}

/// Everything `hydroelastic modes` reports.
#[derive(Debug, Clone, Serialize)]
pub struct ModesReport {
    /// Girder length (m).
    pub length: f64,
    /// Number of beam elements.
    pub elements: usize,
    /// Normalisation of the shapes.
    pub normalisation: Normalisation,
    /// Total structural mass (kg).
    pub total_mass: f64,
    /// Displaced mass ρ L B T (kg), for comparison with the structural mass.
    pub displaced_mass: f64,
    /// Longitudinal centre of mass from the stern (m).
    pub centre_of_mass: f64,
    /// The modes, rigid first.
    pub modes: Vec<ModeReport>,
    /// Generalised mass matrix M_rs (rows and columns in mode order).
    pub generalised_mass_matrix: Vec<Vec<f64>>,
    /// Generalised stiffness matrix K_rs.
    pub generalised_stiffness_matrix: Vec<Vec<f64>>,
    /// Hydrostatic restoring matrix C_rs = ρ g B ∫ w_r w_s dx.
    pub restoring_matrix: Vec<Vec<f64>>,
    /// Water density used for the restoring matrix.
    pub water_density: f64,
    /// Gravity used for the restoring matrix.
    pub gravity: f64,
}

/// The computed modes of a case, in both representations.
#[derive(Debug, Clone)]
pub struct CaseModes {
    /// The report.
    pub report: ModesReport,
    /// The finite-element modes.
    pub fe: Vec<Mode>,
    /// The polynomial fits of the chosen degree, as modes.
    pub fitted: Vec<Mode>,
    /// The representation the case asks to drive the fluid with.
    pub driving: ShapeSource,
}

impl CaseModes {
    /// The modes that drive the fluid.
    pub fn driving_modes(&self) -> &[Mode] {
        match self.driving {
            ShapeSource::Fe => &self.fe,
            ShapeSource::Polynomial => &self.fitted,
        }
    }
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
        .collect()
}

/// Runs the dry-mode analysis of a case.
pub fn analyse(case: &Case) -> Result<CaseModes> {
    let hull = case.hull()?;
    let spec = case.modes()?;
    let water = case.water()?;
    let model = BeamModel::new(hull.length, case.beam()?).map_err(|e| case_error!("{e}"))?;
    let dm = dry_modes(&model, spec.elastic, spec.normalisation).context("dry-mode analysis")?;
    let l = hull.length;
    let fe: Vec<Mode> = dm.modes.iter().map(|d| d.mode.clone()).collect();
    let mut fitted = Vec::new();
    let mut reports = Vec::new();
    for d in &dm.modes {
        let fit = fit_polynomial(|x| d.mode.w(x), l, spec.fit_degree, 400);
        fitted.push(Mode::new(
            d.mode.name.clone(),
            d.mode.kind,
            l,
            Shape::Polynomial(fit.polynomial.clone()),
        ));
        let by_degree = REPORTED_DEGREES
            .map(|deg| {
                (
                    deg,
                    fit_polynomial(|x| d.mode.w(x), l, deg, 400).max_error_relative_to_bow,
                )
            })
            .collect();
        reports.push(ModeReport {
            name: d.mode.name.clone(),
            kind: d.mode.kind,
            omega: d.omega,
            frequency_hz: d.omega / (2.0 * std::f64::consts::PI),
            nodes: d.nodes.clone(),
            generalised_mass: d.generalised_mass,
            generalised_stiffness: d.generalised_stiffness,
            fit: FitReport {
                degree: spec.fit_degree,
                max_error: fit.max_error,
                max_error_relative_to_bow: fit.max_error_relative_to_bow,
                coefficients_x_metres: fit.polynomial.metre_coefficients(),
            },
            fit_error_by_degree: by_degree,
        });
    }
    let breaks = model.property_breaks();
    let gm = modes::generalised_mass(
        &fe,
        l,
        &|x| model.mass_per_length(x),
        &breaks,
        model.point_masses(),
    );
    let gk = modes::generalised_stiffness(&fe, l, &|x| model.bending_stiffness(x), &breaks);
    let c = modes::restoring_matrix(
        &fe,
        l,
        water.density,
        water.gravity,
        &|_| hull.breadth,
        0.0,
        l,
        &[],
    );
    Ok(CaseModes {
        report: ModesReport {
            length: l,
            elements: model.spec.elements,
            normalisation: spec.normalisation,
            total_mass: dm.total_mass,
            displaced_mass: water.density * hull.displacement_volume(),
            centre_of_mass: dm.centre_of_mass,
            modes: reports,
            generalised_mass_matrix: rows(&gm),
            generalised_stiffness_matrix: rows(&gk),
            restoring_matrix: rows(&c),
            water_density: water.density,
            gravity: water.gravity,
        },
        fe,
        fitted,
        driving: spec.shape_source,
    })
}
