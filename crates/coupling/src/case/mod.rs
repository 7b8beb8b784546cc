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

/// What a case file describes, decided once from its tables ([`Case::kind`]): what
/// `check` checks and which commands run it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaseKind {
    /// `[radiation]`: a sweep of forced jobs (`sweep`, `run`).
    Radiation,
    /// `[coupled]`: a two-way coupled run (`couple`).
    Coupled,
    /// `[fluid]` with `[tank]`, `[[blocks]]` or `[particles]` and no body: a fluid-only
    /// run (`simulate`).
    Fluid,
    /// `[hull]` and `[beam]` without a fluid: the dry modes alone (`modes`).
    Modes,
}

impl CaseKind {
    /// The commands that run a case of this kind.
    pub fn commands(self) -> &'static str {
        match self {
            CaseKind::Radiation => "`sweep` and `run`",
            CaseKind::Coupled => "`couple`",
            CaseKind::Fluid => "`simulate`",
            CaseKind::Modes => "`modes`",
        }
    }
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

    /// The kind of case its tables make it; a case with both `[radiation]` and
    /// `[coupled]`, or with none of the tables a command runs, is refused naming them.
    pub fn kind(&self) -> Result<CaseKind> {
        let geometry = self.tank.is_some() || !self.blocks.is_empty() || self.particles.is_some();
        match (self.radiation.is_some(), self.coupled.is_some()) {
            (true, true) => bail!(
                "the case has both [radiation] and [coupled]: a case is either a sweep of \
                 forced jobs or a coupled run; put them in two files"
            ),
            (true, false) => Ok(CaseKind::Radiation),
            (false, true) => Ok(CaseKind::Coupled),
            (false, false) if self.fluid.is_some() && geometry => Ok(CaseKind::Fluid),
            (false, false) if self.fluid.is_some() => bail!(
                "the case has a [fluid] table but nothing to run it on: a fluid-only case \
                 needs [tank], [[blocks]] or [particles]; a body needs [radiation] or [coupled]"
            ),
            (false, false) if self.hull.is_some() && self.beam.is_some() => Ok(CaseKind::Modes),
            (false, false) => bail!(
                "the case has none of [radiation], [coupled], [fluid] with a [tank], or \
                 [hull] with a [beam]: nothing to check or run"
            ),
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The kind follows the tables; a case with both a sweep and a coupled run, a fluid
    /// with nothing to run on, or no table a command runs is refused, naming the
    /// tables.
    #[test]
    fn a_case_is_of_the_kind_its_tables_make_it() {
        let kind = |text: &str| Case::parse(text).unwrap().kind();
        let hull = "[hull]\nlength = 10.0\nbreadth = 2.0\ndepth = 2.0\ndraft = 1.0\n";
        let beam = "[beam]\nbending_stiffness = 1e9\nmass_per_length = 2000.0\n";
        assert_eq!(kind(&format!("{hull}{beam}")).unwrap(), CaseKind::Modes);
        let tank = "[fluid]\ndx = 0.1\n[run]\nduration = 1.0\n[[blocks]]\nmin = [0.0, 0.0, 0.0]\nmax = [1.0, 0.1, 0.5]\n";
        assert_eq!(kind(tank).unwrap(), CaseKind::Fluid);
        let default = include_str!("../../../../cases/default.toml");
        assert_eq!(kind(default).unwrap(), CaseKind::Radiation);
        let e = kind("[fluid]\ndx = 0.1\n").unwrap_err().to_string();
        assert!(e.contains("[tank], [[blocks]] or [particles]"), "{e}");
        let e = kind(&format!("{hull}\n")).unwrap_err().to_string();
        assert!(e.contains("[hull] with a [beam]"), "{e}");
        let coupled = include_str!("../../../../cases/heave-decay.toml");
        assert_eq!(kind(coupled).unwrap(), CaseKind::Coupled);
        let both = coupled.replace(
            "[coupled]",
            "[radiation]\nmodes = [\"heave\"]\nfrequencies = [1.0]\namplitude = 0.1\n\
             [radiation.tank]\ndepth = 8.0\n\n[coupled]",
        );
        let e = kind(&both).unwrap_err().to_string();
        assert!(e.contains("both [radiation] and [coupled]"), "{e}");
    }
}
