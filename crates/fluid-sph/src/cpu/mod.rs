//! The CPU backend: right-hand-side evaluations with rayon over the sorted view.

pub mod density_gradient;
pub mod mdbc;
pub mod pairs;
pub mod shifting;
pub mod view;

use rayon::prelude::*;

use crate::SphError;
use crate::eos::Tait;
use crate::ghosts::{DomainCondition, Ghost, make_ghosts};
use crate::kernel::Wendland;
use crate::particles::{Kind, Particles};
use pairs::{PairConstants, PairSums, evaluate_chunk};
use view::View;

/// Targets per parallel task.
const CHUNK: usize = 512;

/// Results of one right-hand-side evaluation, in master order.
#[derive(Debug, Default)]
pub struct Rhs {
    /// Pair-term acceleration (no gravity) of every particle; for body particles the
    /// fluid force per unit mass.
    pub acc: Vec<[f32; 3]>,
    /// dρ/dt.
    pub drho: Vec<f32>,
    /// ν of eq. (13).
    pub nu: Vec<f32>,
    /// Sound speed c(ρ).
    pub cs: Vec<f32>,
}

/// Buffers of the CPU backend, reused between evaluations.
#[derive(Debug, Default)]
pub struct CpuEvaluator {
    /// The sorted sources of the last evaluation.
    pub view: View,
    ghosts: Vec<Ghost>,
    sums: Vec<PairSums>,
    /// mDBC densities of the last evaluation by master index (NaN where not used).
    pub boundary_rho: Vec<f64>,
    gradients: Vec<[f32; 3]>,
    /// The GPU pair-term stage, when the GPU backend was chosen: the same sums over
    /// the same view, evaluated by wgpu instead of rayon.
    pub gpu: Option<crate::gpu::pairs::GpuPairs>,
}

/// Settings of the modified dynamic boundary condition.
#[derive(Debug, Clone, Copy)]
pub struct MdbcSettings {
    /// The kernel.
    pub kernel: Wendland,
    /// ρ₀.
    pub rho0: f64,
    /// Lowest boundary density allowed, if any.
    pub floor: Option<f64>,
}

impl CpuEvaluator {
    /// An evaluator whose pair terms run on `gpu` when given.
    pub fn with_gpu(gpu: Option<crate::gpu::pairs::GpuPairs>) -> Self {
        Self {
            gpu,
            ..Default::default()
        }
    }

    /// Evaluates the pair terms of every particle. With `mdbc`, boundary particles that
    /// have ghost nodes first take their density from the fluid ([`mdbc`]), left in
    /// `boundary_rho` for the caller to store.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &mut self,
        parts: &Particles,
        conditions: &[DomainCondition],
        eos: &Tait,
        kernel: &Wendland,
        k: &PairConstants,
        mdbc: Option<MdbcSettings>,
        out: &mut Rhs,
    ) -> Result<(), SphError> {
        self.ghosts = make_ghosts(conditions, &parts.pos, kernel.support());
        self.view.build(
            parts,
            &self.ghosts,
            eos,
            kernel.support(),
            k.radius as usize,
        )?;
        if let Some(m) = mdbc {
            mdbc::ghost_densities(&self.view, parts, &m.kernel, m.rho0, &mut self.boundary_rho);
            if let Some(f) = m.floor {
                for r in self
                    .boundary_rho
                    .iter_mut()
                    .filter(|r| r.is_finite() && **r < f)
                {
                    *r = f;
                }
            }
            self.view
                .set_boundary_densities(&self.boundary_rho, &self.ghosts, eos);
        } else {
            self.boundary_rho.clear();
        }
        let n = parts.len();
        if k.gradient_diffusion {
            density_gradient::renormalised_gradients(
                &self.view,
                n,
                &self.ghosts,
                k,
                &mut self.gradients,
            );
            self.view.set_density_gradients(&self.gradients);
        }
        let view = &self.view;
        if let Some(gpu) = self.gpu.as_mut() {
            gpu.evaluate(view, n, k, &mut self.sums)?;
        } else {
            self.sums.clear();
            self.sums.resize(view.len(), PairSums::default());
            self.sums
                .par_chunks_mut(CHUNK)
                .enumerate()
                .for_each(|(c, slot)| evaluate_chunk(view, c * CHUNK, slot, n, k));
        }
        out.acc.resize(n, [0.0; 3]);
        out.drho.resize(n, 0.0);
        out.nu.resize(n, 0.0);
        out.cs.resize(n, 0.0);
        let sums = &self.sums;
        (&mut out.acc, &mut out.drho, &mut out.nu, &mut out.cs)
            .into_par_iter()
            .zip(view.view_of.par_iter())
            .for_each(|((a, d, nu, cs), &v)| {
                let s = &sums[v as usize];
                *a = s.acc;
                *d = s.drho;
                *nu = s.nu;
                *cs = view.cs[v as usize];
            });
        Ok(())
    }

    /// The periodic and mirrored images of the last evaluation (the view's entries
    /// past the particle count).
    pub fn ghosts(&self) -> &[Ghost] {
        &self.ghosts
    }

    /// Bytes held by the evaluator's buffers (view, ghosts, pair sums).
    pub fn memory_bytes(&self) -> usize {
        self.view.memory_bytes()
            + self.ghosts.capacity() * std::mem::size_of::<Ghost>()
            + self.sums.capacity() * std::mem::size_of::<PairSums>()
            + self.gradients.capacity() * std::mem::size_of::<[f32; 3]>()
    }

    /// Master order that sorts particles by cell, from the last evaluation (real
    /// particles in view order).
    pub fn sorted_order(&self, n: usize) -> Vec<u32> {
        self.view
            .src
            .iter()
            .copied()
            .filter(|&s| (s as usize) < n)
            .collect()
    }

    /// Neighbours and candidates per fluid particle of the last evaluation (a sampled
    /// estimate over at most 2000 particles), for reports.
    pub fn neighbour_statistics(&self, parts: &Particles, support: f64) -> (f64, f64) {
        let view = &self.view;
        let Some(grid) = view.grid else {
            return (0.0, 0.0);
        };
        let fluid: Vec<usize> = (0..parts.len())
            .filter(|&i| parts.kind[i] == Kind::Fluid)
            .collect();
        if fluid.is_empty() {
            return (0.0, 0.0);
        }
        let stride = (fluid.len() / 2000).max(1);
        let r = grid.radius as i32;
        let (mut nb, mut cand, mut count) = (0usize, 0usize, 0usize);
        for &i in fluid.iter().step_by(stride) {
            let v = view.view_of[i] as usize;
            let c = view.cell[v];
            let p = parts.pos[i];
            for dz in -r..=r {
                for dy in -r..=r {
                    for boundary in [false, true] {
                        for j in view.row(c, dy, dz, boundary) {
                            cand += 1;
                            let corner = grid.corner(view.cell[j]);
                            let q = [
                                corner[0] + view.ox[j] as f64,
                                corner[1] + view.oy[j] as f64,
                                corner[2] + view.oz[j] as f64,
                            ];
                            let d2 = (0..3).map(|a| (p[a] - q[a]).powi(2)).sum::<f64>();
                            if d2 < support * support && d2 > 0.0 {
                                nb += 1;
                            }
                        }
                    }
                }
            }
            count += 1;
        }
        (nb as f64 / count as f64, cand as f64 / count as f64)
    }
}
