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
