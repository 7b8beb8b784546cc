//! The TOML case file: one file describes the hull, its beam model, the modes, the
//! water, the SPH scheme, the tank and the forced-oscillation sweep. Each command
//! reads the tables it needs and says which one is missing.

mod errors;
pub use errors::{Context, Result};
pub(crate) use errors::{bail, case_error};
mod fluid_case;
mod hull;
mod modes_spec;
mod reference;
mod set;

use std::path::{Path, PathBuf};

use serde::Deserialize;

pub use fluid_case::{BlockSpec, FluidTables, ParticleFileSpec, RunSpec, TankSpec};
pub use hull::{HullSpec, WaterSpec};
pub use modes_spec::{ModesSpec, ShapeSource};
pub use reference::{
    DEEP_WATER_TANH, JobDepth, LoadedReference, RECORD_PREFIX, ReferenceDepth, ReferenceSpec,
};
pub use set::{Setting, apply_to_scheme};

/// A whole case file.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Free text describing the case.
    #[serde(default)]
    pub description: Option<String>,
    /// `[hull]`: main particulars of the box hull.
    pub hull: Option<HullSpec>,
    /// `[beam]`: the hull girder as an Euler–Bernoulli beam.
    pub beam: Option<beam::BeamSpec>,
    /// `[modes]`: which modes, their normalisation, fits and kinematics.
    pub modes: Option<ModesSpec>,
    /// `[water]`: density and gravity.
    pub water: Option<WaterSpec>,
    /// `[fluid]`: the SPH scheme.
    pub fluid: Option<fluid_sph::SchemeSpec>,
    /// `[run]`: duration and output intervals.
    pub run: Option<RunSpec>,
    /// `[tank]`: a box tank with walls.
    pub tank: Option<TankSpec>,
    /// `[[blocks]]`: fluid blocks.
    #[serde(default)]
    pub blocks: Vec<BlockSpec>,
    /// `[particles]`: a particle list instead of tank and blocks.
    pub particles: Option<ParticleFileSpec>,
    /// Free-surface height for hydrostatic initial densities.
    pub free_surface: Option<f64>,
    /// `[[conditions]]`: periodic boundaries and symmetry planes.
    #[serde(default)]
    pub conditions: Vec<fluid_sph::DomainCondition>,
    /// `[[damping]]`: damping zones.
    #[serde(default)]
    pub damping: Vec<fluid_sph::DampingZone>,
    /// `[[pressure_probes]]`.
    #[serde(default)]
    pub pressure_probes: Vec<fluid_sph::probes::PressureProbe>,
    /// `[[surface_gauges]]`.
    #[serde(default)]
    pub surface_gauges: Vec<fluid_sph::probes::SurfaceGauge>,
    /// `[radiation]`: the forced-oscillation sweep, with `[radiation.tank]`.
    pub radiation: Option<crate::RadiationSpec>,
    /// `[coupled]`: a two-way coupled run, with `[coupled.tank]` and
    /// `[coupled.modes.<name>]`.
    pub coupled: Option<crate::CoupledSpec>,
    /// `[reference]`: coefficients to overlay on the plots.
    pub reference: Option<ReferenceSpec>,
    /// Where the file was read from (for messages and default output folders).
    #[serde(skip)]
    pub path: Option<PathBuf>,
    /// Run even where the memory estimate exceeds what the machine has available
    /// (`--force`; not a key of the file).
    #[serde(skip)]
    pub force_memory: bool,
    /// The text it was parsed from, to which `--set` applies.
    #[serde(skip)]
    pub source: String,
    /// The `--set`s applied to it (passed on to a parallel sweep's jobs).
    #[serde(skip)]
    pub settings: Vec<Setting>,
}

impl Case {
    /// Reads and parses a case file; unknown or misspelt keys and wrong types are
    /// reported with the key and its line.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read case file {}", path.display()))?;
        let mut case =
            Self::parse(&text).with_context(|| format!("in case file {}", path.display()))?;
        case.path = Some(path.to_path_buf());
        Ok(case)
    }

    /// Parses case text.
    pub fn parse(text: &str) -> Result<Self> {
        let mut case: Case = toml::from_str(text).map_err(|e| case_error!("{e}"))?;
        case.source = text.to_string();
        Ok(case)
    }

    /// A short name for output folders: the file stem, or "case".
    pub fn stem(&self) -> String {
        self.path
            .as_ref()
            .and_then(|p| p.file_stem())
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "case".into())
    }

    /// Why a run of `particles` particles is refused for want of memory, naming the key
    /// that sets their number; `None` where it fits, where the machine's available
    /// memory cannot be read, or with `--force`.
    pub fn memory_problem(&self, particles: f64) -> Option<String> {
        memory_problem(particles, self.force_memory)
    }

    /// The `[hull]` table, validated.
    pub fn hull(&self) -> Result<&HullSpec> {
        let Some(h) = &self.hull else {
            bail!("the case has no [hull] table (length, breadth, depth, draft)")
        };
        h.validate()?;
        Ok(h)
    }

    /// The `[beam]` table.
    pub fn beam(&self) -> Result<&beam::BeamSpec> {
        self.beam.as_ref().ok_or_else(|| {
            case_error!(
                "the case has no [beam] table (bending_stiffness and mass_per_length are required)"
            )
        })
    }

    /// The `[modes]` table, or its defaults when absent.
    pub fn modes(&self) -> Result<ModesSpec> {
        let m = self.modes.clone().unwrap_or_default();
        m.validate(self.hull()?)?;
        Ok(m)
    }

    /// The `[fluid]` table.
    pub fn fluid(&self) -> Result<&fluid_sph::SchemeSpec> {
        self.fluid
            .as_ref()
            .ok_or_else(|| case_error!("the case has no [fluid] table (dx is required)"))
    }

    /// The `[run]` table, validated.
    pub fn run(&self) -> Result<&RunSpec> {
        let r = self
            .run
            .as_ref()
            .ok_or_else(|| case_error!("the case has no [run] table (duration is required)"))?;
        r.validate()?;
        Ok(r)
    }

    /// The fluid-only geometry tables.
    pub fn fluid_tables(&self) -> FluidTables {
        FluidTables {
            run: self.run.clone(),
            tank: self.tank.clone(),
            blocks: self.blocks.clone(),
            particles: self.particles.clone(),
            free_surface: self.free_surface,
            conditions: self.conditions.clone(),
            damping: self.damping.clone(),
            pressure_probes: self.pressure_probes.clone(),
            surface_gauges: self.surface_gauges.clone(),
        }
    }

    /// Folder of the case file (relative paths in it are resolved from there).
    pub fn base_dir(&self) -> PathBuf {
        self.path
            .as_ref()
            .and_then(|p| p.parent())
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// The `[fluid]` scheme with ρ₀ and g from `[water]`, validated.
    pub fn scheme_with_water(&self) -> Result<fluid_sph::SchemeSpec> {
        let water = self.water()?;
        let mut scheme = self.fluid()?.clone();
        scheme.density = water.density;
        scheme.gravity = water.gravity;
        scheme.validate().map_err(crate::CouplingError::from)?;
        Ok(scheme)
    }

    /// The `[hull]` as the coupling crate's box hull.
    pub fn box_hull(&self) -> Result<crate::BoxHull> {
        Ok(self.hull()?.to_box_hull())
    }

    /// The `[water]` table, or its defaults when absent.
    pub fn water(&self) -> Result<WaterSpec> {
        let w = self.water.clone().unwrap_or_default();
        w.validate()?;
        Ok(w)
    }
}

/// Why a run of `particles` particles does not fit in the machine's available memory,
/// naming the key that sets their number; `None` where it fits, where the available
/// memory cannot be read, or when `force` (`--force`) says to run it anyway.
pub fn memory_problem(particles: f64, force: bool) -> Option<String> {
    if force {
        return None;
    }
    let why = fluid_sph::memory::shortfall(particles, fluid_sph::memory::available()?)?;
    Some(format!(
        "{why}: fluid.dx sets the particle count (a larger dx or a smaller domain fits), or --force runs it anyway"
    ))
}
