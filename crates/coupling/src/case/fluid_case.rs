//! Tables of a fluid-only case (`hydroelastic simulate`): run control, the tank,
//! fluid blocks, a particle list, domain conditions, damping zones and probes.

use std::path::{Path, PathBuf};

use super::errors::{Context, Result, bail, case_error};
use serde::{Deserialize, Serialize};

use fluid_sph::probes::{PressureProbe, SurfaceGauge};
use fluid_sph::setup::{
    Faces, add_points, add_tank_walls, box_walls_count, initial_gravity, lattice, lattice_count,
    read_particles_csv,
};
use fluid_sph::{
    Constants, DampingZone, DomainCondition, Kind, LinearBody, Particles, SchemeSpec, Setup,
};

/// `[run]`: how long and what to write.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Simulated time (s).
    pub duration: f64,
    /// Interval of ParaView particle files (s of simulated time); none if absent.
    #[serde(default)]
    pub vtk_interval: Option<f64>,
    /// Interval of probe samples (s); every step if absent and probes exist.
    #[serde(default)]
    pub probe_interval: Option<f64>,
    /// Interval of checkpoints (s of simulated time); none if absent.
    #[serde(default)]
    pub checkpoint_interval: Option<f64>,
}

impl RunSpec {
    /// Checks the values.
    pub fn validate(&self) -> Result<()> {
        if !(self.duration.is_finite() && self.duration > 0.0) {
            bail!(
                "run.duration must be a positive time in seconds (got {})",
                self.duration
            );
        }
        for (k, v) in [
            ("run.vtk_interval", self.vtk_interval),
            ("run.probe_interval", self.probe_interval),
            ("run.checkpoint_interval", self.checkpoint_interval),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                bail!("{k} must be a positive time in seconds (got {v})");
            }
        }
        Ok(())
    }
}

fn default_layers() -> usize {
    2
}

/// `[tank]`: a box whose inside is [min, max], with walls of `layers` particle layers on
/// the listed faces ("-x", "+x", "-y", "+y", "-z", "+z").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TankSpec {
    /// Inner lower corner (m).
    pub min: [f64; 3],
    /// Inner upper corner (m).
    pub max: [f64; 3],
    /// Faces with walls.
    pub walls: Vec<String>,
    /// Wall particle layers [2, as in the paper].
    #[serde(default = "default_layers")]
    pub layers: usize,
}

impl TankSpec {
    /// The faces, checked.
    pub fn faces(&self) -> Result<Faces> {
        let mut f = [false; 6];
        for (i, w) in self.walls.iter().enumerate() {
            let k = match w.as_str() {
                "-x" => 0,
                "+x" => 1,
                "-y" => 2,
                "+y" => 3,
                "-z" => 4,
                "+z" => 5,
                other => bail!(
                    "tank.walls[{i}] = \"{other}\" is not a face; use \"-x\", \"+x\", \"-y\", \"+y\", \"-z\" or \"+z\""
                ),
            };
            f[k] = true;
        }
        Ok(Faces(f))
    }
}

/// `[[blocks]]`: a block of fluid on the lattice, [min, max].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlockSpec {
    /// Lower corner (m).
    pub min: [f64; 3],
    /// Upper corner (m).
    pub max: [f64; 3],
}

/// `[particles]`: a particle list in the DualSPHysics CSV format (optionally gzipped).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleFileSpec {
    /// Path, relative to the case file.
    pub csv: PathBuf,
}

/// The geometry and run tables of a fluid-only case.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FluidTables {
    /// `[run]`.
    pub run: Option<RunSpec>,
    /// `[tank]`.
    pub tank: Option<TankSpec>,
    /// `[[blocks]]`.
    pub blocks: Vec<BlockSpec>,
    /// `[particles]`.
    pub particles: Option<ParticleFileSpec>,
    /// Height of the free surface for the hydrostatic initial density; the top of the
    /// highest block if absent.
    pub free_surface: Option<f64>,
    /// `[[conditions]]`: periodic boundaries and mirror planes.
    pub conditions: Vec<DomainCondition>,
    /// `[[damping]]`.
    pub damping: Vec<DampingZone>,
    /// `[[pressure_probes]]`.
    pub pressure_probes: Vec<PressureProbe>,
    /// `[[surface_gauges]]`.
    pub surface_gauges: Vec<SurfaceGauge>,
}

fn read_particle_file(path: &Path, mass: f64) -> Result<Particles> {
    let bytes = std::fs::read(path)
        .with_context(|| format!("particles.csv: cannot read {}", path.display()))?;
    let text: Vec<u8> = if path.extension().is_some_and(|e| e == "gz") {
        use std::io::Read;
        let mut d = flate2::read::GzDecoder::new(&bytes[..]);
        let mut out = Vec::new();
        d.read_to_end(&mut out)
            .with_context(|| format!("particles.csv: {} is not valid gzip", path.display()))?;
        out
    } else {
        bytes
    };
    read_particles_csv(std::io::BufReader::new(&text[..]), mass)
        .map_err(|e| case_error!("particles.csv: {e}"))
}

impl FluidTables {
    /// Builds the solver set-up; `base` is the case file's folder.
    /// The particles [`FluidTables::setup`] would make from the blocks and the tank at
    /// spacing `dx`, counted without making them (a particle file is not counted: its
    /// size is its own).
    pub fn estimated_particles(&self, dx: f64) -> f64 {
        let blocks: f64 = self
            .blocks
            .iter()
            .map(|b| lattice_count(b.min, b.max, dx))
            .sum();
        let walls = self.tank.as_ref().map_or(0.0, |t| {
            t.faces()
                .map_or(0.0, |f| box_walls_count(t.min, t.max, dx, t.layers, f))
        });
        blocks + walls
    }

    pub fn setup(&self, scheme: &SchemeSpec, base: &Path) -> Result<Setup> {
        scheme.validate().map_err(crate::CouplingError::from)?;
        for (i, c) in self.conditions.iter().enumerate() {
            c.validate(&format!("conditions[{i}]"))
                .map_err(crate::CouplingError::from)?;
        }
        for (i, d) in self.damping.iter().enumerate() {
            d.validate(&format!("damping[{i}]"))
                .map_err(crate::CouplingError::from)?;
        }
        let dx = scheme.dx;
        for (i, b) in self.blocks.iter().enumerate() {
            if (0..3)
                .any(|a| b.max[a] <= b.min[a] || !b.max[a].is_finite() || !b.min[a].is_finite())
            {
                bail!(
                    "blocks[{i}]: max must exceed min on every axis (got {:?} – {:?})",
                    b.min,
                    b.max
                );
            }
        }
        let top = self
            .blocks
            .iter()
            .map(|b| b.max[2])
            .fold(f64::MIN, f64::max);
        let bottom = self
            .blocks
            .iter()
            .map(|b| b.min[2])
            .chain(self.tank.iter().map(|t| t.min[2]))
            .fold(f64::MAX, f64::min);
        let surface = self.free_surface.unwrap_or(top);
        let mut parts = match &self.particles {
            Some(p) => {
                if !self.blocks.is_empty() || self.tank.is_some() {
                    bail!("particles.csv replaces [tank] and [[blocks]]; give one or the other");
                }
                read_particle_file(
                    &base.join(&p.csv),
                    scheme.density * scheme.dimensions().lattice_volume(dx),
                )?
            }
            None => Particles::default(),
        };
        let depth = if self.particles.is_some() {
            let zs: Vec<f64> = (0..parts.len())
                .filter(|&i| parts.kind[i] == Kind::Fluid)
                .map(|i| parts.pos[i][2])
                .collect();
            let (lo, hi) = zs
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), &z| (a.min(z), b.max(z)));
            (hi - lo + dx).max(dx)
        } else {
            if self.blocks.is_empty() {
                bail!("the case has no fluid: give [[blocks]] or [particles]");
            }
            surface - bottom
        };
        let c = Constants::new(scheme, depth);
        let g0 = initial_gravity(scheme);
        for b in &self.blocks {
            add_points(
                &mut parts,
                &lattice(b.min, b.max, dx),
                Kind::Fluid,
                &c,
                g0,
                surface,
            );
        }
        if let Some(t) = &self.tank {
            if (0..3)
                .any(|a| t.max[a] <= t.min[a] || !t.max[a].is_finite() || !t.min[a].is_finite())
            {
                bail!(
                    "tank: max must exceed min on every axis (got {:?} – {:?})",
                    t.min,
                    t.max
                );
            }
            if t.layers == 0 || t.layers > 6 {
                bail!("tank.layers must be between 1 and 6 (got {})", t.layers);
            }
            add_tank_walls(
                &mut parts,
                t.min,
                t.max,
                t.layers,
                t.faces()?,
                &c,
                g0,
                surface,
            );
        }
        Ok(Setup {
            scheme: scheme.clone(),
            particles: parts,
            water_depth: depth,
            conditions: self.conditions.clone(),
            damping: self.damping.clone(),
            body: LinearBody::default(),
            domain: None,
        })
    }
}
