//! A named mode: a shape, a scale factor from normalisation and its kind.

use serde::{Deserialize, Serialize};

use crate::shape::Shape;

/// Rigid-body or elastic (distortion) mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeKind {
    /// Rigid-body motion (heave, pitch): no strain energy.
    Rigid,
    /// Elastic distortion (2VB, 3VB, ...).
    Elastic,
}

/// A mode shape's fore-aft symmetry about the girder's midpoint, x = L/2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Parity {
    /// w(L − x) = w(x): heave, 2VB, 4VB of a beam symmetric fore and aft.
    Even,
    /// w(L − x) = −w(x): pitch about midship, 3VB, 5VB.
    Odd,
}

/// How mode shapes are scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Normalisation {
    /// Unit bow displacement w(L) = 1, the paper's choice: pitch becomes
    /// (x − L/2)/(L/2) and the generalised coordinate is the bow displacement in metres.
    #[default]
    Bow,
    /// Unit generalised mass ∫ m w² dx (+ point masses) = 1.
    Mass,
}

/// A mode shape with its name, kind and normalisation scale: w(x) = scale · shape(x).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Short name: "heave", "pitch", "2VB", "3VB", ...
    pub name: String,
    /// Rigid or elastic.
    pub kind: ModeKind,
    /// Length of the girder the shape is defined on, x ∈ [0, L].
    pub length: f64,
    /// The underlying shape.
    pub shape: Shape,
    /// Factor applied to the shape.
    pub scale: f64,
}

impl Mode {
    /// A mode with unit scale.
    pub fn new(name: impl Into<String>, kind: ModeKind, length: f64, shape: Shape) -> Self {
        Self {
            name: name.into(),
            kind,
            length,
            shape,
            scale: 1.0,
        }
    }

    /// Rigid heave, w = 1 (already unit at the bow).
    pub fn heave(length: f64) -> Self {
        Self::new("heave", ModeKind::Rigid, length, Shape::Heave)
    }

    /// Rigid pitch about `pivot`, scaled to unit bow displacement: w = (x − pivot)/(L − pivot).
    pub fn pitch(length: f64, pivot: f64) -> Self {
        let mut m = Self::new("pitch", ModeKind::Rigid, length, Shape::Pitch { pivot });
        m.scale = 1.0 / (length - pivot);
        m
    }

    /// Deflection w(x).
    pub fn w(&self, x: f64) -> f64 {
        self.scale * self.shape.w(x)
    }

    /// Slope w'(x).
    pub fn slope(&self, x: f64) -> f64 {
        self.scale * self.shape.slope(x)
    }

    /// Curvature w''(x).
    pub fn curvature(&self, x: f64) -> f64 {
        self.scale * self.shape.curvature(x)
    }

    /// Displacement of the bow, w(L).
    pub fn bow(&self) -> f64 {
        self.w(self.length)
    }

    /// Rescales to unit bow displacement. Fails (returns false, leaves the mode as is)
    /// when the bow is a node of the shape.
    pub fn normalise_to_bow(&mut self) -> bool {
        let b = self.shape.w(self.length);
        if b.abs() < 1e-12 * self.max_abs_shape() {
            return false;
        }
        self.scale = 1.0 / b;
        true
    }

    /// Rescales to unit generalised mass given that mass of the current shape.
    pub fn normalise_to_mass(&mut self, generalised_mass: f64) {
        self.scale /= generalised_mass.sqrt();
    }

    /// Flips the sign so the bow displacement is positive (no-op if it already is, or
    /// if the bow is a node).
    pub fn make_bow_positive(&mut self) {
        if self.bow() < 0.0 {
            self.scale = -self.scale;
        }
    }

    /// The shape's parity about midship, judged at 201 points: even or odd where
    /// w(L − x) ∓ w(x) stays within `tolerance` of the largest |w| everywhere, `None`
    /// where it is neither (pitch about another point, a beam of uneven mass). On a hull
    /// symmetric fore and aft, a force of one parity does no work on a motion of the
    /// other, so the couplings between an even and an odd mode vanish.
    pub fn parity(&self, tolerance: f64) -> Option<Parity> {
        let peak = self.max_abs_shape();
        if peak == 0.0 {
            return None;
        }
        let worst = |sign: f64| {
            (0..=100)
                .map(|i| {
                    let x = self.length * i as f64 / 200.0;
                    (self.shape.w(self.length - x) - sign * self.shape.w(x)).abs()
                })
                .fold(0.0, f64::max)
        };
        if worst(1.0) <= tolerance * peak {
            Some(Parity::Even)
        } else if worst(-1.0) <= tolerance * peak {
            Some(Parity::Odd)
        } else {
            None
        }
    }

    fn max_abs_shape(&self) -> f64 {
        (0..=200)
            .map(|i| self.shape.w(self.length * i as f64 / 200.0).abs())
            .fold(0.0, f64::max)
    }

    /// Positions of the nodes (zero crossings of w) inside the girder, found on a
    /// grid of 2000 intervals and refined by bisection.
    pub fn node_positions(&self) -> Vec<f64> {
        let n = 2000;
        let xs = |i: usize| self.length * i as f64 / n as f64;
        let mut nodes = Vec::new();
        let peak = self.max_abs_shape();
        if peak == 0.0 {
            return nodes;
        }
        // Values below this are treated as zero: a node that falls exactly on a grid
        // point is then found between the significant values either side of it.
        let tiny = 1e-12 * peak;
        let mut prev: Option<(f64, f64)> = None; // last significant (x, w)
        for i in 0..=n {
            let x = xs(i);
            let cur = self.shape.w(x);
            if cur.abs() <= tiny {
                continue;
            }
            if let Some((xp, wp)) = prev
                && wp.signum() != cur.signum()
            {
                let (mut a, mut b) = (xp, x);
                for _ in 0..60 {
                    let m = 0.5 * (a + b);
                    if self.shape.w(m).signum() == wp.signum() {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                nodes.push(0.5 * (a + b));
            }
            prev = Some((x, cur));
        }
        nodes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::free_free::FreeFreeShape;
    use approx::assert_relative_eq;

    #[test]
    fn parity_tells_even_from_odd_modes_and_finds_neither_off_midship() {
        let elastic = |n| {
            Mode::new(
                "vb",
                ModeKind::Elastic,
                120.0,
                Shape::FreeFree(FreeFreeShape::new(n, 120.0)),
            )
        };
        assert_eq!(Mode::heave(120.0).parity(1e-9), Some(Parity::Even));
        assert_eq!(Mode::pitch(120.0, 60.0).parity(1e-9), Some(Parity::Odd));
        assert_eq!(elastic(1).parity(1e-9), Some(Parity::Even)); // 2VB
        assert_eq!(elastic(2).parity(1e-9), Some(Parity::Odd)); // 3VB
        assert_eq!(elastic(3).parity(1e-9), Some(Parity::Even)); // 4VB
        // pitch about a point 1 m aft of midship: the shape is x - 59, so
        // w(L - x) + w(x) = 2 m everywhere against a largest |w| of 61 m (3.3 %)
        let off = Mode::pitch(120.0, 59.0);
        assert_eq!(off.parity(1e-2), None);
        assert_eq!(off.parity(0.05), Some(Parity::Odd));
    }

    #[test]
    fn pitch_is_unit_at_the_bow_and_zero_at_the_pivot() {
        let p = Mode::pitch(120.0, 60.0);
        assert_relative_eq!(p.w(120.0), 1.0);
        assert_relative_eq!(p.w(60.0), 0.0);
        assert_relative_eq!(p.w(0.0), -1.0);
        assert_relative_eq!(p.slope(30.0), 1.0 / 60.0);
    }

    #[test]
    fn free_free_modes_have_the_named_number_of_nodes() {
        for n in 1..=4 {
            let mut m = Mode::new(
                format!("{}VB", n + 1),
                ModeKind::Elastic,
                120.0,
                Shape::FreeFree(FreeFreeShape::new(n, 120.0)),
            );
            assert!(m.normalise_to_bow());
            assert_relative_eq!(m.bow(), 1.0, max_relative = 1e-12);
            assert_eq!(m.node_positions().len(), n + 1);
        }
        // the 2-node nodes of a uniform free-free beam lie at 0.2242 L and 0.7758 L
        let m = Mode::new(
            "2VB",
            ModeKind::Elastic,
            1.0,
            Shape::FreeFree(FreeFreeShape::new(1, 1.0)),
        );
        let nodes = m.node_positions();
        assert_relative_eq!(nodes[0], 0.2242, epsilon = 1e-4);
        assert_relative_eq!(nodes[1], 0.7758, epsilon = 1e-4);
    }
}
