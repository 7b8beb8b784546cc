//! Built-in validation cases: the hydrostatic tank of Adami, Hu & Adams (2012, §6) and
//! the dam break of Koshizuka & Oka (1996) (`shared/reference/README.md` §2–3), each
//! in native 2-D, as a quasi-2-D periodic slab, or in 3-D (optionally halved by a
//! symmetry plane).

use crate::body::LinearBody;
use crate::dimensions::Dimensions;
use crate::ghosts::{Axis, DomainCondition};
use crate::particles::{Kind, Particles};
use crate::scheme::{Constants, SchemeSpec};
use crate::setup::{Faces, add_points, add_tank_walls, box_walls, initial_gravity, lattice};
use crate::simulation::Setup;

/// How the third dimension is treated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Layout {
    /// Native 2-D: one plane of particles, the 2-D kernel, masses per metre of y.
    Plane,
    /// Periodic in y, `layers` particle layers thick (1 is enough: the images make up
    /// the rest of the kernel support).
    Slab {
        /// Particle layers across the slab.
        layers: usize,
    },
    /// A tank of the given width in y with walls on both sides; with `half`, only
    /// y ≥ 0 is simulated and a symmetry plane at y = 0 stands for the other half.
    ThreeD {
        /// Tank width in y.
        width: f64,
        /// Simulate half the width with a mirror plane at y = 0.
        half: bool,
    },
}

/// Extent in y, faces with walls, and conditions for a layout.
fn y_layout(layout: Layout, dx: f64) -> ((f64, f64), Faces, Vec<DomainCondition>) {
    match layout {
        // one lattice layer at y = dx/2, no images
        Layout::Plane => ((0.0, dx), Faces::OPEN_TOP_PERIODIC_Y, vec![]),
        Layout::Slab { layers } => {
            let w = layers as f64 * dx;
            (
                (0.0, w),
                Faces::OPEN_TOP_PERIODIC_Y,
                vec![DomainCondition::Periodic {
                    axis: Axis::Y,
                    min: 0.0,
                    max: w,
                }],
            )
        }
        Layout::ThreeD { width, half: false } => {
            ((-0.5 * width, 0.5 * width), Faces::OPEN_TOP, vec![])
        }
        Layout::ThreeD { width, half: true } => (
            (0.0, 0.5 * width),
            Faces([true, true, false, true, true, false]),
            vec![DomainCondition::Mirror {
                axis: Axis::Y,
                position: 0.0,
                side: 1.0,
            }],
        ),
    }
}

/// The hydrostatic tank of Adami et al. (2012, §6): 2 wide, water 0.9 deep, g = 1,
/// c₀ = 10√(gH), ρ₀ = 1000, gravity ramped in over t = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticTank {
    /// Tank width (x).
    pub width: f64,
    /// Water depth H.
    pub depth: f64,
    /// Particle spacing.
    pub dx: f64,
    /// Gravity.
    pub gravity: f64,
    /// Ramp time.
    pub ramp: f64,
    /// Slab or 3-D.
    pub layout: Layout,
}

impl Layout {
    /// The space dimensions a run of this layout has.
    pub fn dimensions(self) -> Dimensions {
        match self {
            Layout::Plane => Dimensions::Two,
            Layout::Slab { .. } | Layout::ThreeD { .. } => Dimensions::Three,
        }
    }

    /// `scheme` with this layout's dimensions.
    fn scheme(self, mut scheme: SchemeSpec) -> SchemeSpec {
        scheme.dimensions = Some(self.dimensions());
        scheme
    }
}

impl HydrostaticTank {
    /// Adami's tank at spacing dx (0.02 in the paper) in native 2-D.
    pub fn adami(dx: f64) -> Self {
        Self {
            width: 2.0,
            depth: 0.9,
            dx,
            gravity: 1.0,
            ramp: 1.0,
            layout: Layout::Plane,
        }
    }

    /// The scheme: defaults with this tank's g, ramp and dimensions.
    pub fn scheme(&self) -> SchemeSpec {
        let mut s = self.layout.scheme(SchemeSpec::with_dx(self.dx));
        s.gravity = self.gravity;
        s.gravity_ramp = Some(self.ramp);
        s
    }

    /// The set-up. Densities start hydrostatic for the gravity at t = 0: for the full
    /// gravity when there is no ramp (the tank starts at rest), uniform ρ₀ under a ramp
    /// (Adami's protocol, where gravity builds the hydrostatic state).
    /// The set-up takes the layout's dimensions whatever `scheme` says.
    pub fn setup(&self, scheme: SchemeSpec) -> Setup {
        let scheme = self.layout.scheme(scheme);
        let c = Constants::new(&scheme, self.depth);
        let g0 = initial_gravity(&scheme);
        let ((y0, y1), faces, conditions) = y_layout(self.layout, self.dx);
        let mut parts = Particles::default();
        let fluid = lattice([0.0, y0, 0.0], [self.width, y1, self.depth], self.dx);
        add_points(&mut parts, &fluid, Kind::Fluid, &c, g0, self.depth);
        let walls = box_walls(
            [0.0, y0, 0.0],
            [self.width, y1, 1.2 * self.depth],
            self.dx,
            2,
            faces,
        );
        add_points(&mut parts, &walls, Kind::Wall, &c, g0, self.depth);
        Setup {
            scheme,
            particles: parts,
            water_depth: self.depth,
            conditions,
            damping: vec![],
            body: LinearBody::default(),
            domain: None,
        }
    }
}

/// The dam break of Koshizuka & Oka (1996): a water column L wide and 2L high at the
/// left wall of a tank 4L long, released at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DamBreak {
    /// Column width L (0.146 m in the experiment).
    pub column: f64,
    /// Particle spacing.
    pub dx: f64,
    /// Slab or 3-D.
    pub layout: Layout,
}

impl DamBreak {
    /// Koshizuka & Oka's column, L = 0.146 m, with L/`resolution` spacing.
    pub fn koshizuka_oka(resolution: usize, layout: Layout) -> Self {
        let column = 0.146;
        Self {
            column,
            dx: column / resolution as f64,
            layout,
        }
    }

    /// Non-dimensional time T = t √(2g/L) of the reference data.
    pub fn nondimensional_time(&self, t: f64, g: f64) -> f64 {
        t * (2.0 * g / self.column).sqrt()
    }

    /// Defaults, with c₀ raised for the front speed 2√(g·2L) of an ideal dam break,
    /// α = 0.05 for this violent flow, and the layout's dimensions.
    pub fn scheme(&self) -> SchemeSpec {
        let mut s = self.layout.scheme(SchemeSpec::with_dx(self.dx));
        s.max_expected_velocity = Some(2.0 * (s.gravity * 2.0 * self.column).sqrt());
        s.alpha = 0.05;
        s
    }

    /// The set-up; it takes the layout's dimensions whatever `scheme` says.
    pub fn setup(&self, scheme: SchemeSpec) -> Setup {
        let scheme = self.layout.scheme(scheme);
        let l = self.column;
        let c = Constants::new(&scheme, 2.0 * l);
        let ((y0, y1), faces, conditions) = y_layout(self.layout, self.dx);
        let mut parts = Particles::default();
        let fluid = lattice([0.0, y0, 0.0], [l, y1, 2.0 * l], self.dx);
        let g0 = initial_gravity(&scheme);
        add_points(&mut parts, &fluid, Kind::Fluid, &c, g0, 2.0 * l);
        let (lo, hi) = ([0.0, y0, 0.0], [4.0 * l, y1, 3.0 * l]);
        add_tank_walls(&mut parts, lo, hi, 2, faces, &c, g0, 2.0 * l);
        Setup {
            scheme,
            particles: parts,
            water_depth: 2.0 * l,
            conditions,
            damping: vec![],
            body: LinearBody::default(),
            domain: None,
        }
    }

    /// Surge-front position: the largest x reached by fluid, plus half a spacing for the
    /// particle's extent. Until the surge meets the far wall (T ≈ 3) the tip of the
    /// tongue running along the floor is the fluid's foremost point. (A band of fixed
    /// height above the floor is no measure: DBC floats the tongue on a gap that grows
    /// with h, and at h = 2.25 dx the whole tongue lies more than 2 dx above the floor.)
    pub fn front(&self, parts: &Particles) -> f64 {
        (0..parts.len())
            .filter(|&i| parts.kind[i] == Kind::Fluid)
            .map(|i| parts.pos[i][0])
            .fold(0.0, f64::max)
            + 0.5 * self.dx
    }
}

/// Koshizuka & Oka (1996) surge front, Z/L at T = t √(2g/L), as distributed with PySPH
/// (`pysph/examples/db_exp_data.py`, BSD-3; `shared/reference/README.md` §2).
pub const KOSHIZUKA_OKA: [(f64, f64); 9] = [
    (0.0, 1.000),
    (0.381, 1.111),
    (0.769, 1.252),
    (1.153, 1.505),
    (1.537, 1.892),
    (1.935, 2.241),
    (2.323, 2.615),
    (2.719, 3.003),
    (3.096, 3.624),
];

/// Linear interpolation in a table of (x, y) with increasing x (extrapolates linearly).
pub fn interpolate(table: &[(f64, f64)], x: f64) -> f64 {
    let k = table.partition_point(|p| p.0 < x).clamp(1, table.len() - 1);
    let (a, b) = (table[k - 1], table[k]);
    a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)
}

/// Martin & Moyce (1952) surge front for a column a wide and 2a high (n² = 2), Z/a at
/// T = t √(2g/a), as distributed with PySPH (`shared/reference/README.md` §2).
pub const MARTIN_MOYCE: [(f64, f64); 8] = [
    (0.832, 1.217),
    (1.219, 1.474),
    (1.997, 2.292),
    (2.547, 2.995),
    (3.345, 4.134),
    (4.034, 4.944),
    (4.418, 5.881),
    (5.091, 6.980),
];

/// How much later than `t` the measured front of `table` (both columns increasing)
/// reaches the position `z` a run has at `t`: T_data(z) − t, by linear interpolation
/// of the table's inverse. Positive when the run leads the data; a constant value over
/// time is a time lag (the experiments' gate removal), not a different front speed.
pub fn front_time_lag(table: &[(f64, f64)], t: f64, z: f64) -> f64 {
    let inverse: Vec<(f64, f64)> = table.iter().map(|&(a, b)| (b, a)).collect();
    interpolate(&inverse, z) - t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run whose front is the data's shifted 0.2 earlier in time shows a lag of 0.2
    /// at every instant, and one that is the data shows none; a slower run lags behind
    /// (negative). With the table's columns left unswapped (interpolating Z at Z) the
    /// first case gives a lag of 1.525 at T = 0.5.
    #[test]
    fn front_time_lag_is_the_shift_between_run_and_data() {
        let table: Vec<(f64, f64)> = (0..6)
            .map(|k| (k as f64, 1.0 + 0.5 * (k as f64).powi(2)))
            .collect();
        let data = |t: f64| interpolate(&table, t);
        for t in [0.5, 1.0, 2.0, 3.3] {
            let lag = front_time_lag(&table, t, data(t + 0.2));
            assert!((lag - 0.2).abs() < 1e-12, "T = {t}: lag {lag}");
            assert!(front_time_lag(&table, t, data(t)).abs() < 1e-12);
            assert!(front_time_lag(&table, t, data(t - 0.1)) < -0.05);
        }
        for &(t, z) in &MARTIN_MOYCE {
            assert!(front_time_lag(&MARTIN_MOYCE, t, z).abs() < 1e-12);
        }
    }
}
