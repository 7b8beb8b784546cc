//! The sorted, f32, structure-of-arrays copy of all neighbour sources (real particles
//! and ghosts) that the pair loops read, rebuilt for every right-hand-side evaluation
//! by a counting sort on the grid key. Buffers are kept between evaluations.

use rayon::prelude::*;

use crate::SphError;
use crate::eos::Tait;
use crate::ghosts::Ghost;
use crate::grid::Grid;
use crate::particles::{Kind, Particles};

/// Source data in sort order.
#[derive(Debug, Default)]
pub struct View {
    /// The grid of this evaluation.
    pub grid: Option<Grid>,
    /// Start of each key's range in sort order (keys + 1 entries).
    pub key_start: Vec<u32>,
    /// Source of each entry: master index if below the particle count, else
    /// particle count + ghost index.
    pub src: Vec<u32>,
    /// Cell of each entry.
    pub cell: Vec<[u32; 3]>,
    /// Kind of each entry's particle.
    pub kind: Vec<Kind>,
    /// Offsets from the cell's lower corner, and the cell's x index as f32.
    pub ox: Vec<f32>,
    /// y offset.
    pub oy: Vec<f32>,
    /// z offset.
    pub oz: Vec<f32>,
    /// Cell x index.
    pub cx: Vec<f32>,
    /// Velocity.
    pub vx: Vec<f32>,
    /// Velocity.
    pub vy: Vec<f32>,
    /// Velocity.
    pub vz: Vec<f32>,
    /// Density.
    pub rho: Vec<f32>,
    /// P/ρ².
    pub prs: Vec<f32>,
    /// Sound speed.
    pub cs: Vec<f32>,
    /// Mass.
    pub mass: Vec<f32>,
    /// Volume m/ρ.
    pub vol: Vec<f32>,
    /// Renormalised density gradient (x, y, z components) for Antuono's diffusion;
    /// empty otherwise.
    pub gx: Vec<f32>,
    /// y component.
    pub gy: Vec<f32>,
    /// z component.
    pub gz: Vec<f32>,
    /// View index of each real particle.
    pub view_of: Vec<u32>,
    keys: Vec<u32>,
    counts: Vec<u32>,
    spos: Vec<[f64; 3]>,
}

fn resize<T: Clone + Default>(v: &mut Vec<T>, n: usize) {
    v.clear();
    v.resize(n, T::default());
}

/// P/ρ² and c from the EOS, with the γ = 7 case done by multiplications.
#[inline]
pub(crate) fn eos_terms(eos: &Tait, rho: f64) -> (f64, f64) {
    let r = rho / eos.rho0;
    let (p, c) = if eos.gamma == 7.0 {
        let r2 = r * r;
        let r3 = r2 * r;
        (eos.b * (r3 * r3 * r - 1.0), eos.c0 * r3)
    } else {
        (
            eos.b * (r.powf(eos.gamma) - 1.0),
            eos.c0 * r.powf(0.5 * (eos.gamma - 1.0)),
        )
    };
    (p / (rho * rho), c)
}

impl View {
    /// Bins and gathers particles and ghosts. `support` is 2h, `radius` the stencil R.
    pub fn build(
        &mut self,
        parts: &Particles,
        ghosts: &[Ghost],
        eos: &Tait,
        support: f64,
        radius: usize,
    ) -> Result<(), SphError> {
        let n = parts.len();
        let total = n + ghosts.len();
        self.spos.clear();
        self.spos.extend_from_slice(&parts.pos);
        self.spos.extend(ghosts.iter().map(|g| g.pos));
        let (lo, hi) = self
            .spos
            .par_iter()
            .fold(
                || ([f64::MAX; 3], [f64::MIN; 3]),
                |(mut lo, mut hi), p| {
                    for a in 0..3 {
                        lo[a] = lo[a].min(p[a]);
                        hi[a] = hi[a].max(p[a]);
                    }
                    (lo, hi)
                },
            )
            .reduce(
                || ([f64::MAX; 3], [f64::MIN; 3]),
                |(l1, h1), (l2, h2)| {
                    (
                        [l1[0].min(l2[0]), l1[1].min(l2[1]), l1[2].min(l2[2])],
                        [h1[0].max(h2[0]), h1[1].max(h2[1]), h1[2].max(h2[2])],
                    )
                },
            );
        let grid = Grid::covering(lo, hi, support, radius)?;
        let kind_of = |s: usize| -> Kind {
            if s < n {
                parts.kind[s]
            } else {
                parts.kind[ghosts[s - n].src as usize]
            }
        };
        // keys
        resize(&mut self.keys, total);
        self.keys
            .par_iter_mut()
            .zip(self.spos.par_iter())
            .enumerate()
            .for_each(|(s, (k, p))| {
                *k = grid.key(grid.cell_of(*p), !kind_of(s).is_fluid()) as u32;
            });
        // counting sort (stable: entries of one key keep source order)
        let nkeys = grid.keys();
        resize(&mut self.counts, nkeys + 1);
        for &k in &self.keys {
            self.counts[k as usize + 1] += 1;
        }
        for i in 0..nkeys {
            self.counts[i + 1] += self.counts[i];
        }
        self.key_start.clear();
        self.key_start.extend_from_slice(&self.counts);
        resize(&mut self.src, total);
        for (s, &k) in self.keys.iter().enumerate() {
            let slot = &mut self.counts[k as usize];
            self.src[*slot as usize] = s as u32;
            *slot += 1;
        }
        // gather
        for v in [
            &mut self.ox,
            &mut self.oy,
            &mut self.oz,
            &mut self.cx,
            &mut self.vx,
            &mut self.vy,
            &mut self.vz,
            &mut self.rho,
            &mut self.prs,
            &mut self.cs,
            &mut self.mass,
            &mut self.vol,
        ] {
            resize(v, total);
        }
        resize(&mut self.cell, total);
        self.kind.clear();
        self.kind.resize(total, Kind::Fluid);
        let spos = &self.spos;
        let src = &self.src;
        (
            &mut self.ox,
            &mut self.oy,
            &mut self.oz,
            &mut self.cx,
            &mut self.cell,
            &mut self.kind,
        )
            .into_par_iter()
            .zip(src.par_iter())
            .for_each(|((ox, oy, oz, cx, cell, kind), &s)| {
                let p = spos[s as usize];
                let c = grid.cell_of(p);
                let corner = grid.corner(c);
                *ox = (p[0] - corner[0]) as f32;
                *oy = (p[1] - corner[1]) as f32;
                *oz = (p[2] - corner[2]) as f32;
                *cx = c[0] as f32;
                *cell = c;
                *kind = kind_of(s as usize);
            });
        (
            &mut self.vx,
            &mut self.vy,
            &mut self.vz,
            &mut self.rho,
            &mut self.prs,
            &mut self.cs,
        )
            .into_par_iter()
            .zip((&mut self.mass, &mut self.vol, src).into_par_iter())
            .for_each(|((vx, vy, vz, rho, prs, cs), (mass, vol, &s))| {
                let s = s as usize;
                let (i, sign) = if s < n {
                    (s, [1.0; 3])
                } else {
                    let g = &ghosts[s - n];
                    (g.src as usize, g.vel_sign)
                };
                let v = parts.vel[i];
                *vx = (v[0] * sign[0]) as f32;
                *vy = (v[1] * sign[1]) as f32;
                *vz = (v[2] * sign[2]) as f32;
                let r = parts.rho[i];
                let (p, c) = eos_terms(eos, r);
                *rho = r as f32;
                *prs = p as f32;
                *cs = c as f32;
                *mass = parts.mass[i] as f32;
                *vol = (parts.mass[i] / r) as f32;
            });
        resize(&mut self.view_of, n);
        for (v, &s) in self.src.iter().enumerate() {
            if (s as usize) < n {
                self.view_of[s as usize] = v as u32;
            }
        }
        self.grid = Some(grid);
        Ok(())
    }

    /// Bytes held by the view's buffers.
    pub fn memory_bytes(&self) -> usize {
        fn b<T>(v: &Vec<T>) -> usize {
            v.capacity() * std::mem::size_of::<T>()
        }
        b(&self.key_start)
            + b(&self.src)
            + b(&self.cell)
            + b(&self.kind)
            + [
                &self.ox, &self.oy, &self.oz, &self.cx, &self.vx, &self.vy, &self.vz, &self.rho,
                &self.prs, &self.cs, &self.mass, &self.vol, &self.gx, &self.gy, &self.gz,
            ]
            .iter()
            .map(|v| b(v))
            .sum::<usize>()
            + b(&self.view_of)
            + b(&self.keys)
            + b(&self.counts)
            + b(&self.spos)
    }

    /// Replaces the density of boundary entries (and their ghost copies) by `rho[master]`
    /// where that is finite (the mDBC densities), updating P/ρ², c and volume.
    pub fn set_boundary_densities(&mut self, rho: &[f64], ghosts: &[Ghost], eos: &Tait) {
        let n = rho.len();
        let src = &self.src;
        (&mut self.rho, &mut self.prs, &mut self.cs, &mut self.vol)
            .into_par_iter()
            .zip((src, &self.mass).into_par_iter())
            .for_each(|((r, prs, cs, vol), (&s, &m))| {
                let s = s as usize;
                let master = if s < n { s } else { ghosts[s - n].src as usize };
                let v = rho[master];
                if v.is_finite() {
                    let (p, c) = eos_terms(eos, v);
                    *r = v as f32;
                    *prs = p as f32;
                    *cs = c as f32;
                    *vol = (m as f64 / v) as f32;
                }
            });
    }

    /// Stores per-entry density gradients (view order) for Antuono's diffusion.
    pub fn set_density_gradients(&mut self, g: &[[f32; 3]]) {
        self.gx.clear();
        self.gy.clear();
        self.gz.clear();
        self.gx.extend(g.iter().map(|v| v[0]));
        self.gy.extend(g.iter().map(|v| v[1]));
        self.gz.extend(g.iter().map(|v| v[2]));
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.src.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.src.is_empty()
    }

    /// Range of entries of kind `boundary` in the stencil row through `cell` offset by
    /// (dy, dz), clipped to the grid; empty when the row lies outside.
    #[inline]
    pub fn row(&self, cell: [u32; 3], dy: i32, dz: i32, boundary: bool) -> std::ops::Range<usize> {
        let g = self.grid.as_ref().expect("view built");
        let r = g.radius as i32;
        let y = cell[1] as i32 + dy;
        let z = cell[2] as i32 + dz;
        if y < 0 || z < 0 || y >= g.dims[1] as i32 || z >= g.dims[2] as i32 {
            return 0..0;
        }
        let x0 = (cell[0] as i32 - r).max(0) as u32;
        let x1 = (cell[0] as i32 + r).min(g.dims[0] as i32 - 1) as u32;
        let a = g.key([x0, y as u32, z as u32], boundary);
        let b = g.key([x1, y as u32, z as u32], boundary);
        self.key_start[a] as usize..self.key_start[b + 1] as usize
    }
}
