//! Energy bookkeeping of a run: the fluid's kinetic, potential and elastic energy, and
//! the power that each dissipative term of the scheme takes from it.
//!
//! Without artificial viscosity, laminar viscosity and density diffusion the pair terms
//! conserve kinetic + potential + elastic energy (the pressure term of eq. 7 exchanges
//! energy with the elastic energy ∫P/ρ² dρ through the continuity equation, eq. 6), so
//! a body's work on the fluid goes into those three, into the damping zones, or into the
//! terms measured here. Each term's power is measured by evaluating the right-hand side
//! of the same state with and without it: for the viscous terms −Σ m_i v_i·Δa_i over
//! fluid and body particles (the pair forces are equal and opposite, so this is the
//! power lost in the pairs), for the diffusion −Σ m_i (P_i/ρ_i²) Δ(dρ_i/dt) over the
//! fluid (its change of the elastic energy).

use crate::cpu::Rhs;
use crate::eos::Tait;
use crate::particles::{Kind, Particles};

/// Energies of the fluid particles at one instant (J, over the simulated particles;
/// mirror and periodic images are not counted).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FluidEnergy {
    /// Σ ½ m v².
    pub kinetic: f64,
    /// Σ m g z.
    pub potential: f64,
    /// Σ m e(ρ), e the elastic energy per unit mass of the Tait equation.
    pub elastic: f64,
}

impl FluidEnergy {
    /// Kinetic + potential + elastic.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential + self.elastic
    }
}

/// Power (W) that each dissipative term takes from the fluid and body at one instant;
/// positive when it removes energy.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Dissipation {
    /// Monaghan's artificial viscosity (fluid–fluid and fluid–body pairs).
    pub artificial_viscosity: f64,
    /// The laminar viscosity term.
    pub laminar_viscosity: f64,
    /// Density diffusion (its change of the elastic energy; it can be of either sign
    /// locally, and with the hydrostatic correction also overall).
    pub density_diffusion: f64,
    /// The part of `density_diffusion` that the still water's hydrostatic pressure
    /// P_H = ρ₀ g (surface − z) makes, −Σ m P_H/ρ² Δ(dρ/dt): the diffusion's volume
    /// changes, dV = −m dρ/ρ², moved between depths against the still water's pressure.
    /// A diffusion that carries density up or down the tank (as the lattice's slow
    /// compaction under gravity makes it do) gives or takes elastic energy there at a
    /// rate of either sign that has nothing to do with a body's motion; the rest,
    /// −Σ m (P − P_H)/ρ² Δ(dρ/dt), is what the diffusion takes from the motion's
    /// pressure field. Zero where no surface was given.
    pub density_diffusion_hydrostatic: f64,
    /// Σ m_b (P_b/ρ_b²) (dρ_b/dt) over the body's particles, dρ_b/dt the continuity
    /// rate the fluid gives them: what the body's work on the fluid loses to its
    /// particles' own compression. The pair terms of a body particle conserve energy
    /// only with that elastic energy counted, so with DBC, which integrates ρ_b by that
    /// rate, this is the rate of an energy stored (zero over a period); mDBC sets ρ_b
    /// from the fluid instead, and a mean over a period is energy the boundary takes (or
    /// gives) without storing it. Not dissipation of the fluid; not in [`Self::total`].
    pub body_compression: f64,
    /// The same over the wall particles, which do no work: with mDBC a mean over a
    /// period is energy the walls take from the fluid.
    pub wall_compression: f64,
}

impl Dissipation {
    /// Sum of the three.
    pub fn total(&self) -> f64 {
        self.artificial_viscosity + self.laminar_viscosity + self.density_diffusion
    }
}

/// The right-hand sides [`powers`] compares: of the whole scheme, and without each
/// dissipative term (`None` where the term is off).
pub(crate) struct Evaluations<'a> {
    pub full: &'a Rhs,
    pub no_artificial_viscosity: Option<&'a Rhs>,
    pub no_laminar_viscosity: Option<&'a Rhs>,
    pub no_diffusion: Option<&'a Rhs>,
}

/// Each particle's share of every power ([`Dissipation`]), summed by region: the
/// viscous terms' −m v·Δa over fluid and body particles (walls do not move), the
/// diffusion's −m (P/ρ²) Δ(dρ/dt) over the fluid (with P the still water's
/// ρ₀ g (surface − z) for its hydrostatic part), and the boundary particles'
/// m (P/ρ²) dρ/dt, ρ the density their pair terms used (mDBC's extrapolated one where
/// it set it, `boundary_rho`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn powers(
    p: &Particles,
    e: &Evaluations<'_>,
    eos: &Tait,
    gravity: f64,
    surface: Option<f64>,
    boundary_rho: &[f64],
    regions: usize,
    region_of: &(dyn Fn(&[f64; 3]) -> usize + Sync),
) -> Vec<Dissipation> {
    let full = e.full;
    let viscous = |i: usize, without: Option<&Rhs>| -> f64 {
        match without {
            Some(w) if p.kind[i] != Kind::Wall => {
                let (v, x, y) = (p.vel[i], full.acc[i], w.acc[i]);
                -p.mass[i] * (0..3).map(|c| v[c] * (x[c] - y[c]) as f64).sum::<f64>()
            }
            _ => 0.0,
        }
    };
    let diffusive = |i: usize, pressure: f64| -> f64 {
        match e.no_diffusion {
            Some(w) if p.kind[i] == Kind::Fluid => {
                let rho = p.rho[i];
                let drho = (full.drho[i] - w.drho[i]) as f64;
                -p.mass[i] * pressure / (rho * rho) * drho
            }
            _ => 0.0,
        }
    };
    let mut out = vec![Dissipation::default(); regions];
    for i in 0..p.len() {
        let Some(d) = out.get_mut(region_of(&p.pos[i])) else {
            continue;
        };
        d.artificial_viscosity += viscous(i, e.no_artificial_viscosity);
        d.laminar_viscosity += viscous(i, e.no_laminar_viscosity);
        d.density_diffusion += diffusive(i, eos.pressure(p.rho[i]));
        if let Some(top) = surface {
            d.density_diffusion_hydrostatic +=
                diffusive(i, eos.rho0 * gravity * (top - p.pos[i][2]).max(0.0));
        }
        if p.kind[i] != Kind::Fluid {
            let rho = boundary_rho
                .get(i)
                .copied()
                .filter(|r| r.is_finite())
                .unwrap_or(p.rho[i]);
            let power = p.mass[i] * eos.pressure(rho) / (rho * rho) * full.drho[i] as f64;
            match p.kind[i] {
                Kind::Body => d.body_compression += power,
                _ => d.wall_compression += power,
            }
        }
    }
    out
}
