//! The neighbour-search grid: cubic cells of side 2h/R covering the particles, with a
//! (2R+1)³-cell stencil (R = cells per kernel support).
//!
//! Cells are ordered with x fastest and, within each row of constant (y, z), the fluid
//! particles of the whole row come before its boundary particles:
//! key = ((z·n_y + y)·2 + boundary)·n_x + x. The 2R+1 cells of a stencil row are then
//! one contiguous range per kind, which keeps the pair loop long and branch-free, and
//! boundary targets (which only see fluid) skip the boundary ranges entirely.
//!
//! Positions enter the pair loop as f32 offsets from the lower corner of their cell
//! plus the cell's integer x index; a pair's separation is rebuilt from those with
//! exact small-integer cell differences. Its error is that of f32 over one cell
//! (≈ 1e-7 of 2h), whatever the size of the domain.

use crate::SphError;

/// Grid geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Lower corner of cell (0, 0, 0).
    pub origin: [f64; 3],
    /// Cell side.
    pub cell: f64,
    /// Number of cells along x, y, z.
    pub dims: [usize; 3],
    /// Stencil half-width R in cells.
    pub radius: usize,
}

/// Most cells a grid may have: beyond this the particles are scattered far apart,
/// which the stability checks should have caught.
const MAX_CELLS: usize = 400_000_000;

impl Grid {
    /// A grid whose cells of side `support / radius` cover the box [lo, hi].
    pub fn covering(
        lo: [f64; 3],
        hi: [f64; 3],
        support: f64,
        radius: usize,
    ) -> Result<Self, SphError> {
        let cell = support / radius as f64;
        let mut dims = [0usize; 3];
        for a in 0..3 {
            let extent = (hi[a] - lo[a]).max(0.0);
            if !extent.is_finite() {
                return Err(SphError::Unstable(format!(
                    "particle positions are not finite (extent along axis {a} is {extent})"
                )));
            }
            dims[a] = (extent / cell).floor() as usize + 1;
        }
        let cells = dims[0].saturating_mul(dims[1]).saturating_mul(dims[2]);
        if cells > MAX_CELLS {
            return Err(SphError::Unstable(format!(
                "the particles spread over {:?} cells ({cells}), more than the neighbour grid allows; some have flown away",
                dims
            )));
        }
        Ok(Self {
            origin: lo,
            cell,
            dims,
            radius,
        })
    }

    /// Integer cell coordinates of a point inside the covered box; points outside are
    /// clamped to the edge cells.
    #[inline]
    pub fn cell_of(&self, p: [f64; 3]) -> [u32; 3] {
        let mut c = [0u32; 3];
        for a in 0..3 {
            // `as usize` truncates and saturates: floor for the non-negative, 0 for the
            // negative and NaN, as max(floor(x), 0) gives, without a call to libm's
            // floor (the baseline x86-64 target has no rounding instruction)
            let k = ((p[a] - self.origin[a]) / self.cell) as usize;
            c[a] = k.min(self.dims[a] - 1) as u32;
        }
        c
    }

    /// Lower corner of a cell.
    #[inline]
    pub fn corner(&self, c: [u32; 3]) -> [f64; 3] {
        [
            self.origin[0] + c[0] as f64 * self.cell,
            self.origin[1] + c[1] as f64 * self.cell,
            self.origin[2] + c[2] as f64 * self.cell,
        ]
    }

    /// Sort key of a cell and kind (0 fluid, 1 boundary).
    #[inline]
    pub fn key(&self, c: [u32; 3], boundary: bool) -> usize {
        let [nx, ny, _] = self.dims;
        ((c[2] as usize * ny + c[1] as usize) * 2 + boundary as usize) * nx + c[0] as usize
    }

    /// Number of keys.
    pub fn keys(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2] * 2
    }
}

#[cfg(test)]
mod tests {
    use super::Grid;

    /// The truncating cell index equals max(floor(x), 0) clamped to the grid, for
    /// points inside, on cell faces, just below the origin, far outside and NaN.
    #[test]
    fn cell_of_is_the_clamped_floor() {
        let g = Grid::covering([-1.0, 0.0, 2.0], [3.0, 1.0, 5.0], 0.5, 2).unwrap();
        let floor_cell = |p: [f64; 3]| -> [u32; 3] {
            let mut c = [0u32; 3];
            for a in 0..3 {
                let k = ((p[a] - g.origin[a]) / g.cell).floor();
                c[a] = (k.max(0.0) as usize).min(g.dims[a] - 1) as u32;
            }
            c
        };
        let values = [
            -7.0,
            -1.1,
            -1.0 - 1e-12,
            -1.0,
            -0.75,
            0.0,
            0.25,
            0.3,
            2.99,
            3.0,
            40.0,
        ];
        for &x in &values {
            for &y in &values {
                for &z in &[1.9, 2.0, 2.6, 4.999, 5.0, 9.0, f64::NAN] {
                    let p = [x, y, z];
                    assert_eq!(g.cell_of(p), floor_cell(p), "{p:?}");
                }
            }
        }
        assert_eq!(g.cell_of([-0.75, 0.3, 2.6]), [1, 1, 2]);
    }
}
