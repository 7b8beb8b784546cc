//! The WCSPH scheme's settings (the `[fluid]` table of a case) and the constants
//! derived from them. Defaults follow the paper (§2) and the issue: h = 1.3 dx,
//! c₀ = 10 √(g d), γ = 7, Fourtakas density diffusion δ = 0.1, α = 0.01, CFL 0.2.

use serde::{Deserialize, Serialize};

use crate::SphError;
use crate::dimensions::Dimensions;
use crate::eos::Tait;
use crate::kernel::Wendland;

/// Density-diffusion term added to the continuity equation (eq. 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DensityDiffusion {
    /// None.
    None,
    /// Molteni & Colagrossi (2009) δ-SPH.
    Molteni,
    /// Fourtakas et al. (2019): Molteni's term with the hydrostatic density difference
    /// removed, so a still tank is not driven away from hydrostatic equilibrium.
    #[default]
    Fourtakas,
    /// Antuono et al. (2010): the difference ρ_j − ρ_i less the linear part given by
    /// renormalised density gradients, so no linear density field is diffused — the
    /// hydrostatic one, and a gravity wave's dynamic pressure at the free surface, where
    /// the truncated kernel makes the other two forms damp waves.
    Antuono,
}

/// How boundary particles get their density.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryModel {
    /// Dynamic boundary condition (Crespo et al. 2007; the paper's §2.2): boundary
    /// particles integrate the continuity equation.
    #[default]
    Dbc,
    /// Modified DBC (English et al. 2022): boundary particles with a ghost node take
    /// the fluid's density extrapolated from it; particles without one (e.g. read from a
    /// particle list) stay DBC.
    Mdbc,
}

fn d_h_coefficient() -> f64 {
    1.3
}
fn d_density() -> f64 {
    1000.0
}
fn d_gravity() -> f64 {
    9.81
}
fn d_coef_sound() -> f64 {
    10.0
}
fn d_gamma() -> f64 {
    7.0
}
fn d_delta() -> f64 {
    0.1
}
fn d_boundary_viscosity() -> f64 {
    1.0
}
fn d_alpha() -> f64 {
    0.01
}
fn d_cfl() -> f64 {
    0.2
}
fn d_band() -> [f64; 2] {
    [0.7, 1.3]
}
fn d_speed_limit() -> f64 {
    1.0
}
fn d_true() -> bool {
    true
}
fn d_cells() -> usize {
    1
}

/// Damped settling (`fluid.settling`): while t < `time`, every fluid particle's velocity
/// is relaxed as v ← v·exp(−rate·dt) after each step, the dynamic relaxation of a
/// lattice start. A still tank started from a lattice rings for seconds (the held
/// barge's heave force is still 2.7 % of its weight rms 4 s into the run, at 9 rad/s),
/// and then the lattice compacts under gravity, the potential energy it gives up
/// stirring the water (0.2 m/s rms in 15 m of water at dx = 1.86 m, from about 5 s). A
/// fast rate (2/s) takes out the ringing but holds the compaction back only while it
/// lasts; a slow one (0.5/s over 24 s there) lets the compaction happen and takes its
/// energy (`tests/settling.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settling {
    /// How long the damping lasts (s), from t = 0.
    pub time: f64,
    /// Relaxation rate σ (1/s).
    pub rate: f64,
}

/// `[fluid]`: the scheme. Every key but `dx` has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SchemeSpec {
    /// Initial particle spacing dx (m).
    pub dx: f64,
    /// Space dimensions, 2 or 3 ([`Dimensions`]): 2 runs the x–z plane natively, with
    /// masses and forces per metre of y [3; a case of a 2-D section or tank takes 2
    /// unless it says otherwise]. Left out of a run's record while unset, so 3-D runs
    /// from before it existed compare equal.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimensions: Option<Dimensions>,
    /// h = h_coefficient · dx [1.3].
    #[serde(default = "d_h_coefficient")]
    pub h_coefficient: f64,
    /// Reference density ρ₀ (kg/m³) [1000].
    #[serde(default = "d_density")]
    pub density: f64,
    /// Gravity g (m/s², acting along −z) [9.81].
    #[serde(default = "d_gravity")]
    pub gravity: f64,
    /// c₀ = coef_sound · √(g · depth) [10], depth being the deepest water of the case.
    #[serde(default = "d_coef_sound")]
    pub coef_sound: f64,
    /// Explicit speed of sound (m/s), replacing the coef_sound rule.
    #[serde(default)]
    pub sound_speed: Option<f64>,
    /// Largest velocity expected (m/s): c₀ is raised to at least 10× this.
    #[serde(default)]
    pub max_expected_velocity: Option<f64>,
    /// Tait exponent γ [7].
    #[serde(default = "d_gamma")]
    pub gamma: f64,
    /// "fourtakas", "molteni" or "none" ["fourtakas"].
    #[serde(default)]
    pub density_diffusion: DensityDiffusion,
    /// δ of the density diffusion [0.1].
    #[serde(default = "d_delta")]
    pub delta: f64,
    /// Monaghan artificial viscosity α [0.01].
    #[serde(default = "d_alpha")]
    pub alpha: f64,
    /// Kinematic viscosity ν₀ (m²/s) of a laminar viscous term besides α, in the form
    /// of Lo & Shao (2002) that DualSPHysics calls "laminar": a_i += Σ_j m_j 4ν₀ (r·∇W)
    /// v_ij / ((ρ_i + ρ_j)(r² + η²)). Water is 1e-6; larger values test how a result
    /// depends on viscosity [0: none].
    #[serde(default)]
    pub laminar_viscosity: f64,
    /// Factor on both viscous terms (α and the laminar ν₀) between a fluid particle and
    /// a boundary particle, wall or body [1: as between fluid particles]. 0 makes walls
    /// and hull free-slip, as potential flow and a full-scale hull nearly are, where
    /// α h c₀/10 is a viscosity 10⁴–10⁵ times water's at a run's spacing (DualSPHysics
    /// calls this `ViscoBoundFactor`). On the default case it lowers the force damping
    /// by less than the run's scatter (docs/notes/2026-12-16-rectangle-mdbc.md).
    #[serde(default = "d_boundary_viscosity")]
    pub boundary_viscosity: f64,
    /// Density diffusion over a fluid particle's boundary neighbours as well as its
    /// fluid ones [false: fluid only]. Fluid-only sums are cut at walls and hull as at
    /// the free surface, so they diffuse the dynamic pressure's gradient normal to the
    /// hull; with mDBC the boundary densities are the fluid's own, extrapolated, and
    /// the sum is whole (DualSPHysics's "Fourtakas full", `DensityDT = 3`). Not with
    /// Antuono's form, whose gradients exist for fluid particles only.
    #[serde(default)]
    pub diffuse_with_boundary: bool,
    /// CFL number of the variable time step (eqs. 13–14) [0.2].
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// A fixed time step (s) instead of the variable one.
    #[serde(default)]
    pub fixed_dt: Option<f64>,
    /// Gravity ramped in over this time (s) as ½(sin(π(t/T − ½)) + 1) (Adami et al. 2012).
    #[serde(default)]
    pub gravity_ramp: Option<f64>,
    /// Damped settling of the start: every fluid velocity relaxed towards rest over the
    /// run's first seconds (`fluid.settling = { time, rate }`), so a tank that starts
    /// from a lattice rings down before a body moves.
    #[serde(default)]
    pub settling: Option<Settling>,
    /// Density outside [low, high] × ρ₀ stops the run as unstable [0.7, 1.3]: fluid,
    /// wall and body particles alike (a boundary particle's density is its pressure on
    /// the fluid, and mDBC extrapolates it from the fluid, so a runaway shows there too).
    #[serde(default = "d_band")]
    pub density_band: [f64; 2],
    /// A fluid particle faster than this multiple of the speed of sound c₀ stops the
    /// run as unstable [1]: weak compressibility needs speeds of about c₀/10, so one at
    /// c₀ is a blow-up even while densities are still in their band.
    #[serde(default = "d_speed_limit")]
    pub speed_limit: f64,
    /// Boundary particles' density is not allowed below ρ₀ (as DualSPHysics does), so
    /// walls never pull fluid towards them [true].
    #[serde(default = "d_true")]
    pub boundary_density_floor: bool,
    /// Cells per kernel support 2h in the neighbour grid: 1 (cells of 2h, 27-cell
    /// stencil) or 2 (cells of h, 125-cell stencil) [1].
    #[serde(default = "d_cells")]
    pub cells_per_support: usize,
    /// Boundary model: "dbc" or "mdbc" ["dbc"].
    #[serde(default)]
    pub boundary: BoundaryModel,
    /// Backend of the pair terms: "cpu", "gpu" or "auto" (a GPU if one exists) ["cpu"].
    #[serde(default)]
    pub backend: crate::gpu::Backend,
    /// On the GPU backend, run the whole step there when the case allows it (see
    /// `gpu::resident`); false evaluates only the pair terms on the GPU and integrates
    /// on the host, as every case the resident step does not cover does [true].
    #[serde(default = "d_true")]
    pub gpu_whole_step: bool,
    /// Particle shifting coefficient A of δr = −A h |v| dt ∇C (Lind et al. 2012), or
    /// none [none]. DualSPHysics's usual value is 2.
    #[serde(default)]
    pub shifting: Option<f64>,
    /// With shifting, correct a shifted particle's density and velocity to first order
    /// for where it moved (Lind et al. 2012, the hydrodynamic variables' Taylor
    /// correction; `cpu::shifting::taylor_corrections`) [false: keep them, as
    /// DualSPHysics does]. Left out of a run's record while false, so runs from before
    /// it existed compare equal.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub shifting_correction: bool,
}

impl SchemeSpec {
    /// The defaults for a particle spacing.
    pub fn with_dx(dx: f64) -> Self {
        Self {
            dx,
            dimensions: None,
            h_coefficient: d_h_coefficient(),
            density: d_density(),
            gravity: d_gravity(),
            coef_sound: d_coef_sound(),
            sound_speed: None,
            max_expected_velocity: None,
            gamma: d_gamma(),
            density_diffusion: DensityDiffusion::default(),
            delta: d_delta(),
            alpha: d_alpha(),
            laminar_viscosity: 0.0,
            boundary_viscosity: d_boundary_viscosity(),
            diffuse_with_boundary: false,
            cfl: d_cfl(),
            fixed_dt: None,
            gravity_ramp: None,
            settling: None,
            density_band: d_band(),
            speed_limit: d_speed_limit(),
            boundary_density_floor: true,
            cells_per_support: d_cells(),
            boundary: BoundaryModel::default(),
            backend: crate::gpu::Backend::default(),
            gpu_whole_step: true,
            shifting: None,
            shifting_correction: false,
        }
    }

    /// Checks every value; errors name the key as `fluid.<key>`.
    pub fn validate(&self) -> Result<(), SphError> {
        let pos = |k: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SphError::invalid(
                    format!("fluid.{k}"),
                    format!("must be positive (got {v})"),
                ))
            }
        };
        pos("dx", self.dx)?;
        pos("h_coefficient", self.h_coefficient)?;
        pos("density", self.density)?;
        if !(self.gravity.is_finite() && self.gravity >= 0.0) {
            return Err(SphError::invalid(
                "fluid.gravity",
                format!("must be ≥ 0 (got {})", self.gravity),
            ));
        }
        if self.gravity == 0.0 && self.sound_speed.is_none() {
            return Err(SphError::invalid(
                "fluid.sound_speed",
                "is required when fluid.gravity = 0 (c0 = coef_sound √(g d) would vanish)",
            ));
        }
        pos("coef_sound", self.coef_sound)?;
        pos("gamma", self.gamma)?;
        pos("cfl", self.cfl)?;
        if let Some(c) = self.sound_speed {
            pos("sound_speed", c)?;
        }
        if let Some(v) = self.max_expected_velocity {
            pos("max_expected_velocity", v)?;
        }
        if let Some(dt) = self.fixed_dt {
            pos("fixed_dt", dt)?;
        }
        if let Some(t) = self.gravity_ramp {
            pos("gravity_ramp", t)?;
        }
        if let Some(st) = self.settling {
            pos("settling.time", st.time)?;
            pos("settling.rate", st.rate)?;
        }
        if !(self.delta.is_finite() && (0.0..=1.0).contains(&self.delta)) {
            return Err(SphError::invalid(
                "fluid.delta",
                format!("must lie in [0, 1] (got {})", self.delta),
            ));
        }
        if !(self.alpha.is_finite() && (0.0..=1.0).contains(&self.alpha)) {
            return Err(SphError::invalid(
                "fluid.alpha",
                format!("must lie in [0, 1] (got {})", self.alpha),
            ));
        }
        if !(self.laminar_viscosity.is_finite() && self.laminar_viscosity >= 0.0) {
            return Err(SphError::invalid(
                "fluid.laminar_viscosity",
                format!("must be ≥ 0 m²/s (got {})", self.laminar_viscosity),
            ));
        }
        if !(self.boundary_viscosity.is_finite() && self.boundary_viscosity >= 0.0) {
            return Err(SphError::invalid(
                "fluid.boundary_viscosity",
                format!(
                    "must be ≥ 0, a factor on the fluid–boundary viscous terms (got {})",
                    self.boundary_viscosity
                ),
            ));
        }
        if self.diffuse_with_boundary && self.density_diffusion == DensityDiffusion::Antuono {
            return Err(SphError::invalid(
                "fluid.diffuse_with_boundary",
                "cannot be used with density_diffusion = \"antuono\" (its density gradients \
                 exist for fluid particles only); use \"fourtakas\" or \"molteni\"",
            ));
        }
        if let Some(a) = self.shifting
            && !(a.is_finite() && a > 0.0 && a <= 10.0)
        {
            return Err(SphError::invalid(
                "fluid.shifting",
                format!("must lie in (0, 10] (got {a})"),
            ));
        }
        if self.shifting_correction && self.shifting.is_none() {
            return Err(SphError::invalid(
                "fluid.shifting_correction",
                "corrects shifted particles, so it needs fluid.shifting (a coefficient, e.g. 2.0)",
            ));
        }
        if self.cfl > 1.0 {
            return Err(SphError::invalid(
                "fluid.cfl",
                format!("must not exceed 1 (got {})", self.cfl),
            ));
        }
        if !(self.h_coefficient >= 1.0 && self.h_coefficient <= 2.5) {
            return Err(SphError::invalid(
                "fluid.h_coefficient",
                format!(
                    "must lie in [1, 2.5] (got {}); too few neighbours or too many",
                    self.h_coefficient
                ),
            ));
        }
        let [lo, hi] = self.density_band;
        if !(lo > 0.0 && lo < 1.0 && hi > 1.0 && hi.is_finite()) {
            return Err(SphError::invalid(
                "fluid.density_band",
                format!("must be [low, high] with 0 < low < 1 < high (got [{lo}, {hi}])"),
            ));
        }
        if !(self.speed_limit > 0.0 && self.speed_limit.is_finite()) {
            return Err(SphError::invalid(
                "fluid.speed_limit",
                format!(
                    "must be a positive multiple of c0 (got {})",
                    self.speed_limit
                ),
            ));
        }
        if !(1..=2).contains(&self.cells_per_support) {
            return Err(SphError::invalid(
                "fluid.cells_per_support",
                format!("must be 1 or 2 (got {})", self.cells_per_support),
            ));
        }
        Ok(())
    }

    /// The space dimensions of the run (3 where the scheme does not say).
    pub fn dimensions(&self) -> Dimensions {
        self.dimensions.unwrap_or_default()
    }

    /// The diffusive limit of the explicit laminar viscous term, dt ≤ 0.125 h²/ν₀, for
    /// smoothing length `h`; none without that term.
    pub fn viscous_time_step_limit(&self, h: f64) -> Option<f64> {
        (self.laminar_viscosity > 0.0).then(|| 0.125 * h * h / self.laminar_viscosity)
    }

    /// The variable step the scheme takes at rest in water `depth` deep: eq. 13's
    /// acoustic limit, CFL · h / c₀.
    pub fn rest_time_step(&self, depth: f64) -> f64 {
        self.cfl * self.h_coefficient * self.dx / self.speed_of_sound(depth)
    }

    /// A warning where `fixed_dt` is longer than [`Self::rest_time_step`], naming the
    /// key and both steps: an explicit step past the acoustic limit makes the run
    /// unstable.
    pub fn fixed_step_warning(&self, depth: f64) -> Option<String> {
        let dt = self.fixed_dt?;
        let c0 = self.speed_of_sound(depth);
        let cfl_step = self.rest_time_step(depth);
        (dt > cfl_step).then(|| {
            format!(
                "warning: fluid.fixed_dt = {dt:e} s is {:.1} × the step the scheme takes at rest \
                 ({cfl_step:.3e} s: fluid.cfl = {} · h / c0, c0 = {c0:.1} m/s): the run may go unstable",
                dt / cfl_step,
                self.cfl
            )
        })
    }

    /// Speed of sound for water of the given depth (the deepest of the case).
    pub fn speed_of_sound(&self, depth: f64) -> f64 {
        let mut c = self
            .sound_speed
            .unwrap_or(self.coef_sound * (self.gravity * depth.max(self.dx)).sqrt());
        if let Some(v) = self.max_expected_velocity {
            c = c.max(10.0 * v);
        }
        c
    }
}

/// Constants of a run derived from the scheme and the water depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constants {
    /// Particle spacing.
    pub dx: f64,
    /// Smoothing length.
    pub h: f64,
    /// Kernel.
    pub kernel: Wendland,
    /// Equation of state.
    pub eos: Tait,
    /// Gravity magnitude (full, after any ramp).
    pub gravity: f64,
    /// Mass of a lattice particle, ρ₀ dx³ (2-D: ρ₀ dx², per metre of y).
    pub particle_mass: f64,
    /// η² = 0.01 h² in the viscosity and diffusion denominators.
    pub eta2: f64,
}

impl Constants {
    /// Derives the constants; `depth` is the deepest water, used for c₀.
    pub fn new(spec: &SchemeSpec, depth: f64) -> Self {
        let h = spec.h_coefficient * spec.dx;
        let c0 = spec.speed_of_sound(depth);
        Self {
            dx: spec.dx,
            h,
            kernel: Wendland::in_dimensions(h, spec.dimensions()),
            eos: Tait::new(spec.density, c0, spec.gamma),
            gravity: spec.gravity,
            particle_mass: spec.density * spec.dimensions().lattice_volume(spec.dx),
            eta2: 0.01 * h * h,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed step past the one the scheme would take at rest is warned of, naming
    /// the key; one within it, or the variable step, is not.
    #[test]
    fn a_fixed_step_past_the_cfl_step_is_warned_of() {
        let mut s = SchemeSpec::with_dx(0.1);
        assert_eq!(s.fixed_step_warning(1.0), None);
        // CFL 0.2 · 0.13 m / (10 √9.81 m/s) = 8.301e-4 s
        s.fixed_dt = Some(5e-4);
        assert_eq!(s.fixed_step_warning(1.0), None);
        s.fixed_dt = Some(1.0);
        let w = s.fixed_step_warning(1.0).expect("a warning");
        assert!(
            w.contains("fluid.fixed_dt = 1e0 s") && w.contains("8.301e-4"),
            "{w}"
        );
    }
}
