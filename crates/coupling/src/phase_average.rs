//! Phase-averaged flow round a heaving section: the fluid velocity on a grid in the
//! x-z plane round the hull, sampled at fixed phases of the forced motion in every
//! period of the steady window and averaged per phase, and its vorticity
//! ω_y = ∂u/∂z − ∂w/∂x. A single snapshot's vorticity is dominated by particle noise
//! on the scale of dx; averaging over periods keeps what repeats with the motion (the
//! vortices shed at the bilges) and lets the noise fall as 1/√(periods).
//!
//! Phase k of N is the instant ω(t − t_s) = 2πk/N after the motion's start t_s: k = 0
//! is q = 0 moving up, k = N/4 the top of the stroke.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::CouplingError;
use crate::geometry::TankLayout;

fn d_phases() -> usize {
    8
}

/// `[radiation.phase_average]`: where and how finely the phase average is taken.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseAverageSpec {
    /// Phases per period [8].
    #[serde(default = "d_phases")]
    pub phases: usize,
    /// Grid spacing (m) [dx / 2].
    #[serde(default)]
    pub cell: Option<f64>,
    /// How far the grid reaches beyond the hull's side and below its keel (m) [twice
    /// the draft].
    #[serde(default)]
    pub margin: Option<f64>,
}

impl PhaseAverageSpec {
    /// Checks the table: a section run only (`section_layers`), 1-64 phases, positive
    /// lengths.
    pub fn validate(&self, section: bool) -> Result<(), CouplingError> {
        if !section {
            return Err(CouplingError::invalid(
                "radiation.phase_average",
                "needs a quasi-2-D section run (radiation.section_layers): the grid lies in its x-z plane",
            ));
        }
        if !(1..=64).contains(&self.phases) {
            return Err(CouplingError::invalid(
                "radiation.phase_average.phases",
                format!("must be between 1 and 64 (got {})", self.phases),
            ));
        }
        for (key, v) in [("cell", self.cell), ("margin", self.margin)] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(CouplingError::invalid(
                    format!("radiation.phase_average.{key}"),
                    format!("must be positive (got {v})"),
                ));
            }
        }
        Ok(())
    }
}

/// The vorticity of a phase average split over the phases, per grid node (`None`
/// where a phase has no vorticity there).
#[derive(Debug, Clone, PartialEq)]
pub struct VorticityParts {
    /// The mean over the phases.
    pub steady: Vec<Option<f64>>,
    /// The amplitude of the first harmonic in the phase.
    pub first_harmonic: Vec<Option<f64>>,
}

impl VorticityParts {
    /// Splits the vorticity of every phase, in order ([`PhaseAverage::vorticity`]), into
    /// its part that is the same at every phase (a mean circulation, steady streaming)
    /// and the amplitude of its first harmonic in the phase (what oscillates with the
    /// motion, such as vortices shed and swept back at a bilge), at the nodes with a
    /// vorticity at every phase; `None` with fewer than 3 phases, which do not resolve
    /// the first harmonic.
    pub fn of<P: AsRef<[Option<f64>]>>(phases: &[P]) -> Option<Self> {
        if phases.len() < 3 {
            return None;
        }
        let nf = phases.len() as f64;
        let (steady, first_harmonic) = (0..phases[0].as_ref().len())
            .map(|i| {
                let v: Option<Vec<f64>> = phases.iter().map(|f| f.as_ref()[i]).collect();
                let Some(v) = v else {
                    return (None, None);
                };
                let mean = v.iter().sum::<f64>() / nf;
                let (mut c, mut s) = (0.0, 0.0);
                for (k, x) in v.iter().enumerate() {
                    let a = std::f64::consts::TAU * k as f64 / nf;
                    c += x * a.cos();
                    s += x * a.sin();
                }
                (Some(mean), Some(2.0 / nf * c.hypot(s)))
            })
            .unzip();
        Some(Self {
            steady,
            first_harmonic,
        })
    }
}

/// The sums of the phase average as a run goes, kept between resumed runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseAverage {
    /// Phases per period.
    pub phases: usize,
    /// Grid abscissae (m, tank frame).
    pub xs: Vec<f64>,
    /// Grid heights (m, tank frame; the still surface is at the layout's depth).
    pub zs: Vec<f64>,
    /// The plane's y (the middle of the slab).
    pub y: f64,
    /// Start of the motion t_s (s) and its period (s).
    pub start: f64,
    /// Period of the motion (s).
    pub period: f64,
    /// Σu, Σw and the samples in the fluid, per (phase, z, x), x fastest.
    pub sum_u: Vec<f64>,
    /// Σw.
    pub sum_w: Vec<f64>,
    /// Samples in which the node was in the fluid.
    pub count: Vec<u32>,
    /// Samples taken, per phase.
    pub samples: Vec<u32>,
    /// Time of the last sample (s): a resumed run repeats the time since its
    /// checkpoint, and samples up to this one are not taken twice.
    pub last_time: f64,
}

impl PhaseAverage {
    /// An empty average on the grid `spec` lays round the hull of `layout` (a section
    /// halved at midship: from the mirror plane to the side plus the margin, from the
    /// keel less the margin to half a draft above the still surface).
    pub fn new(spec: &PhaseAverageSpec, layout: &TankLayout, start: f64, period: f64) -> Self {
        let cell = spec.cell.unwrap_or(0.5 * layout.dx);
        let margin = spec.margin.unwrap_or(2.0 * layout.draft);
        let x0 = if layout.mirror_x {
            0.5 * cell
        } else {
            layout.hull_lo[0] - margin
        };
        let x1 = (layout.hull_hi[0] + margin).min(layout.tank_hi[0]);
        let z0 = (layout.hull_lo[2] - margin).max(layout.tank_lo[2]);
        let z1 = layout.depth + 0.5 * layout.draft;
        let axis = |a: f64, b: f64| -> Vec<f64> {
            let n = ((b - a) / cell).floor() as usize + 1;
            (0..n).map(|i| a + i as f64 * cell).collect()
        };
        let (xs, zs) = (axis(x0, x1), axis(z0, z1));
        let n = spec.phases * xs.len() * zs.len();
        Self {
            phases: spec.phases,
            y: layout
                .slab
                .map_or(0.5 * (layout.hull_lo[1] + layout.hull_hi[1]), |w| 0.5 * w),
            xs,
            zs,
            start,
            period,
            sum_u: vec![0.0; n],
            sum_w: vec![0.0; n],
            count: vec![0; n],
            samples: vec![0; spec.phases],
            last_time: f64::NEG_INFINITY,
        }
    }

    /// The grid's points, z-major (x fastest), as [`Self::add`] takes their velocities.
    pub fn points(&self) -> Vec<[f64; 3]> {
        self.zs
            .iter()
            .flat_map(|&z| self.xs.iter().map(move |&x| [x, self.y, z]))
            .collect()
    }

    /// The phase a step from `t0` to `t1` reaches, if it crosses one of the phase
    /// instants t_s + (m + k/N) T; `None` before the motion starts or at a time already
    /// sampled.
    pub fn phase_crossed(&self, t0: f64, t1: f64) -> Option<usize> {
        if t1 <= self.last_time || t1 < self.start {
            return None;
        }
        let step = self.period / self.phases as f64;
        let (a, b) = ((t0 - self.start) / step, (t1 - self.start) / step);
        let k = (b + 1e-9).floor();
        (k > (a + 1e-9).floor()).then(|| (k as i64).rem_euclid(self.phases as i64) as usize)
    }

    /// Adds one sample at `time` of the grid's velocities (`None` outside the fluid).
    pub fn add(&mut self, phase: usize, time: f64, velocities: &[Option<[f64; 3]>]) {
        let n = self.xs.len() * self.zs.len();
        assert_eq!(velocities.len(), n, "one velocity per grid point");
        let base = phase * n;
        for (i, v) in velocities.iter().enumerate() {
            if let Some(v) = v {
                self.sum_u[base + i] += v[0];
                self.sum_w[base + i] += v[2];
                self.count[base + i] += 1;
            }
        }
        self.samples[phase] += 1;
        self.last_time = time;
    }

    /// The mean (u, w) of `phase` at every node that was in the fluid in at least half
    /// of its samples (nodes near the free surface are in and out of the water).
    pub fn mean(&self, phase: usize) -> Vec<Option<(f64, f64)>> {
        let n = self.xs.len() * self.zs.len();
        let need = self.samples[phase].div_ceil(2).max(1);
        (0..n)
            .map(|i| {
                let j = phase * n + i;
                let c = self.count[j];
                (c >= need).then(|| (self.sum_u[j] / c as f64, self.sum_w[j] / c as f64))
            })
            .collect()
    }

    /// The vorticity ω_y = ∂u/∂z − ∂w/∂x of `phase`'s mean flow by central differences,
    /// at the nodes whose four neighbours have a mean.
    pub fn vorticity(&self, phase: usize) -> Vec<Option<f64>> {
        self.vorticity_of(&self.mean(phase))
    }

    /// The vorticity of a mean flow on this grid ([`Self::mean`] of a phase).
    pub fn vorticity_of(&self, mean: &[Option<(f64, f64)>]) -> Vec<Option<f64>> {
        let (nx, nz) = (self.xs.len(), self.zs.len());
        let at = |ix: usize, iz: usize| mean[iz * nx + ix];
        (0..nz)
            .flat_map(|iz| (0..nx).map(move |ix| (ix, iz)))
            .map(|(ix, iz)| {
                if ix == 0 || iz == 0 || ix + 1 == nx || iz + 1 == nz {
                    return None;
                }
                let (l, r) = (at(ix - 1, iz)?, at(ix + 1, iz)?);
                let (d, u) = (at(ix, iz - 1)?, at(ix, iz + 1)?);
                let du_dz = (u.0 - d.0) / (self.zs[iz + 1] - self.zs[iz - 1]);
                let dw_dx = (r.1 - l.1) / (self.xs[ix + 1] - self.xs[ix - 1]);
                Some(du_dz - dw_dx)
            })
            .collect()
    }
}

/// The running sums' file, beside the job's checkpoint, so a resumed run goes on with
/// the samples it had.
pub const STATE: &str = "phase_average.json";

impl PhaseAverage {
    /// An empty average of `run`'s job, from the start of its motion, one phase set a
    /// period.
    pub fn of_run(spec: &PhaseAverageSpec, run: &crate::radiation::RadiationRun) -> Self {
        Self::new(spec, &run.layout, run.motion.start, run.job.period())
    }

    /// The average a run in `dir` goes on with: with `resume`, the sums kept in its
    /// [`STATE`] file (refused where they were taken on another grid or with other
    /// phases than `spec` now gives), else `fresh`.
    pub fn resume_or(fresh: Self, dir: &Path, resume: bool) -> Result<Self, CouplingError> {
        let path = dir.join(STATE);
        if !(resume && path.exists()) {
            return Ok(fresh);
        }
        let io = |e: &dyn std::fmt::Display| CouplingError::Io(format!("{}: {e}", path.display()));
        let text = std::fs::read_to_string(&path).map_err(|e| io(&e))?;
        let kept: PhaseAverage = serde_json::from_str(&text).map_err(|e| io(&e))?;
        if kept.phases != fresh.phases
            || kept.xs != fresh.xs
            || kept.zs != fresh.zs
            || kept.start != fresh.start
            || kept.period != fresh.period
        {
            return Err(CouplingError::invalid(
                "radiation.phase_average",
                format!(
                    "{}: the phase average was started on another grid or with other phases \
                     than [radiation.phase_average] now gives; restore the case's \
                     phase_average, or remove the job's folder to run it again",
                    path.display()
                ),
            ));
        }
        Ok(kept)
    }

    /// Takes a sample of `sim`'s velocities if the step from `t0` to `t1` crossed a
    /// phase instant inside the steady window, and saves the sums into `dir`; says
    /// whether it did.
    pub fn sample(
        &mut self,
        sim: &fluid_sph::Simulation,
        (t0, t1): (f64, f64),
        steady: (f64, f64),
        dir: &Path,
    ) -> Result<bool, CouplingError> {
        if t1 < steady.0 || t1 > steady.1 {
            return Ok(false);
        }
        let Some(phase) = self.phase_crossed(t0, t1) else {
            return Ok(false);
        };
        let velocities = sim
            .snapshot()
            .velocities_at(&sim.constants.kernel, &self.points());
        self.add(phase, t1, &velocities);
        let path = dir.join(STATE);
        let text = serde_json::to_string(self)
            .map_err(|e| CouplingError::Io(format!("{}: {e}", path.display())))?;
        std::fs::write(&path, text)
            .map_err(|e| CouplingError::Io(format!("{}: {e}", path.display())))?;
        Ok(true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{BoxHull, TankDesign};

    fn layout() -> TankLayout {
        let hull = BoxHull::box_section(2.0, 1.0, 2.0);
        TankLayout::section(
            &hull,
            &TankDesign::with_depth(5.0),
            2.5057,
            9.81,
            0.25,
            1,
            fluid_sph::Dimensions::Three,
        )
        .unwrap()
    }

    #[test]
    fn the_grid_lies_round_the_hull_and_phases_are_found_at_their_instants() {
        let l = layout();
        let spec = PhaseAverageSpec {
            phases: 4,
            cell: Some(0.1),
            margin: Some(1.0),
        };
        spec.validate(true).unwrap();
        let period = 2.0;
        let pa = PhaseAverage::new(&spec, &l, 3.0, period);
        // from the mirror plane to 1 m beyond the side (B/2 = 1), from 1 m under the
        // keel to half a draft above the still surface
        assert!((pa.xs[0] - 0.05).abs() < 1e-12);
        let last_x = *pa.xs.last().unwrap();
        assert!(last_x <= l.hull_hi[0] + 1.0 + 1e-9 && last_x > l.hull_hi[0] + 0.9);
        assert!((pa.zs[0] - (l.hull_lo[2] - 1.0)).abs() < 1e-9);
        assert!(*pa.zs.last().unwrap() <= l.depth + 0.5 * l.draft + 1e-9);
        assert_eq!(pa.points().len(), pa.xs.len() * pa.zs.len());
        // phase instants every T/4 from t_s = 3 s: 3.0 (k 0), 3.5 (1), 4.0 (2), ...
        assert_eq!(pa.phase_crossed(2.9, 2.99), None);
        assert_eq!(pa.phase_crossed(2.99, 3.01), Some(0));
        assert_eq!(pa.phase_crossed(3.49, 3.51), Some(1));
        assert_eq!(pa.phase_crossed(3.51, 3.6), None);
        assert_eq!(pa.phase_crossed(5.49, 5.51), Some(1));
        assert_eq!(pa.phase_crossed(4.74, 4.76), None);
        // a resumed run does not sample again what it sampled before
        let mut pa = pa;
        pa.last_time = 5.51;
        assert_eq!(pa.phase_crossed(5.49, 5.51), None);
        assert_eq!(pa.phase_crossed(5.99, 6.01), Some(2));
        for bad in [
            PhaseAverageSpec {
                phases: 0,
                ..spec.clone()
            },
            PhaseAverageSpec {
                cell: Some(-1.0),
                ..spec.clone()
            },
        ] {
            assert!(bad.validate(true).is_err());
        }
        let e = spec.validate(false).unwrap_err().to_string();
        assert!(e.contains("radiation.section_layers"), "{e}");
    }

    /// A rotation whose rate is Ω₀ + Ω₁ cos(φ − 0.3) over 4 phases: the steady part of
    /// the vorticity is 2Ω₀ and its first harmonic 2Ω₁; 2 phases give no harmonics.
    #[test]
    fn the_vorticity_splits_into_its_steady_part_and_its_first_harmonic() {
        let l = layout();
        let spec = PhaseAverageSpec {
            phases: 4,
            cell: Some(0.2),
            margin: Some(1.0),
        };
        let mut pa = PhaseAverage::new(&spec, &l, 0.0, 1.0);
        let points = pa.points();
        let (s0, s1) = (0.15, 0.4);
        for k in 0..4 {
            let spin = s0 + s1 * (std::f64::consts::TAU * k as f64 / 4.0 - 0.3).cos();
            let v: Vec<Option<[f64; 3]>> = points
                .iter()
                .map(|p| (p[2] < l.depth).then(|| [spin * p[2], 0.0, -spin * p[0]]))
                .collect();
            pa.add(k, 0.25 * k as f64, &v);
        }
        let vorticity = |pa: &PhaseAverage| -> Vec<Vec<Option<f64>>> {
            (0..pa.phases).map(|k| pa.vorticity(k)).collect()
        };
        let parts = VorticityParts::of(&vorticity(&pa)).unwrap();
        let both: Vec<(f64, f64)> = parts
            .steady
            .iter()
            .zip(&parts.first_harmonic)
            .filter_map(|(a, b)| Some(((*a)?, (*b)?)))
            .collect();
        assert!(both.len() > 20, "{} nodes", both.len());
        for (a, b) in both {
            assert!(
                (a - 2.0 * s0).abs() < 1e-9 && (b - 2.0 * s1).abs() < 1e-9,
                "{a} {b}"
            );
        }
        let two = PhaseAverageSpec { phases: 2, ..spec };
        assert!(VorticityParts::of(&vorticity(&PhaseAverage::new(&two, &l, 0.0, 1.0))).is_none());
    }

    /// A vortex that turns each phase's way plus particle noise: the average over the
    /// samples gives its vorticity, 2Ω in a rigid rotation, at every inner node.
    #[test]
    fn the_average_of_noisy_samples_gives_the_vorticity_of_the_mean_flow() {
        let l = layout();
        let spec = PhaseAverageSpec {
            phases: 2,
            cell: Some(0.1),
            margin: Some(1.0),
        };
        let mut pa = PhaseAverage::new(&spec, &l, 0.0, 1.0);
        let centre = [1.0, 0.0, l.hull_lo[2]];
        let points = pa.points();
        let mut seed = 3u64;
        let mut noise = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            0.05 * ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
        };
        for m in 0..200 {
            for phase in 0..2 {
                // phase 0 turns one way (Ω = 0.8), phase 1 the other; nodes above the
                // still surface are out of the water
                let spin = if phase == 0 { 0.8 } else { -0.8 };
                let v: Vec<Option<[f64; 3]>> = points
                    .iter()
                    .map(|p| {
                        (p[2] < l.depth).then(|| {
                            [
                                spin * (p[2] - centre[2]) + noise(),
                                0.0,
                                -spin * (p[0] - centre[0]) + noise(),
                            ]
                        })
                    })
                    .collect();
                pa.add(phase, m as f64 + 0.5 * phase as f64, &v);
            }
        }
        assert_eq!(pa.samples, [200, 200]);
        for (phase, spin) in [(0, 0.8), (1, -0.8)] {
            let w = pa.vorticity(phase);
            let inner: Vec<f64> = w.iter().flatten().copied().collect();
            assert!(inner.len() > w.len() / 2, "{} of {}", inner.len(), w.len());
            for v in &inner {
                // ω_y = ∂u/∂z − ∂w/∂x = Ω + Ω; the noise of the mean is 0.05/√12/√200
                // per sample over a difference of 0.2 m
                assert!((v - 2.0 * spin).abs() < 0.05, "phase {phase}: {v}");
            }
            // out of the water: no mean, no vorticity
            let above = pa.zs.iter().position(|&z| z > l.depth + 0.1).unwrap();
            assert!(pa.mean(phase)[above * pa.xs.len() + 3].is_none());
        }
    }
}
