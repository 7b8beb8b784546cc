//! The density-diffusion forms on a linear density field.
//!
//! A fluid block at rest whose density varies linearly in x and z has no continuity
//! term, so dρ/dt is the diffusion alone. Antuono et al.'s form subtracts the linear part
//! with renormalised gradients and must give zero everywhere, free-surface and corner
//! particles included; Molteni's form diffuses the field at the block's edges, and
//! Fourtakas et al.'s removes only a vertical, hydrostatic gradient.

use fluid_sph::setup::{add_points, lattice};
use fluid_sph::{
    Axis, DensityDiffusion, DomainCondition, Kind, LinearBody, Particles, SchemeSpec, Setup,
    Simulation,
};

/// dρ/dt of a block with ρ = ρ₀ (1 + sx x + sz z), per ρ₀ and per unit time; the largest
/// |dρ/dt| over the particles, scaled by 2 δ h c₀ |∇ρ| / h (the size of the term when it
/// does not vanish).
fn largest_rate(diffusion: DensityDiffusion, sx: f64, sz: f64) -> f64 {
    let dx = 0.1;
    let mut scheme = SchemeSpec::with_dx(dx);
    scheme.density_diffusion = diffusion;
    let c = fluid_sph::Constants::new(&scheme, 1.0);
    let mut parts = Particles::default();
    let pts = lattice([0.0; 3], [1.0, dx, 0.8], dx);
    add_points(&mut parts, &pts, Kind::Fluid, &c, 0.0, 0.0);
    for i in 0..parts.len() {
        let p = parts.pos[i];
        parts.rho[i] = c.eos.rho0 * (1.0 + sx * p[0] + sz * p[2]);
    }
    let mut sim = Simulation::new(Setup {
        scheme: scheme.clone(),
        particles: parts,
        water_depth: 1.0,
        conditions: vec![DomainCondition::Periodic {
            axis: Axis::Y,
            min: 0.0,
            max: dx,
        }],
        damping: vec![],
        body: LinearBody::default(),
        domain: None,
    })
    .unwrap();
    let (_, drho) = sim.evaluate_rates().unwrap();
    let scale = 2.0 * scheme.delta * c.eos.c0 * c.eos.rho0 * (sx * sx + sz * sz).sqrt();
    drho.iter().fold(0.0f64, |m, &d| m.max(d.abs() as f64)) / scale
}

#[test]
fn antuono_diffusion_leaves_any_linear_density_field_alone() {
    // a horizontal gradient of 1 % per metre (a gravity wave's dynamic pressure at the
    // surface has one) and a vertical one
    for (sx, sz) in [(0.01, 0.0), (0.0, -0.01), (0.007, 0.004)] {
        let antuono = largest_rate(DensityDiffusion::Antuono, sx, sz);
        let molteni = largest_rate(DensityDiffusion::Molteni, sx, sz);
        let fourtakas = largest_rate(DensityDiffusion::Fourtakas, sx, sz);
        eprintln!(
            "∇ρ/ρ₀ = ({sx}, {sz}): largest |dρ/dt| / (2δc₀ρ₀|∇ρ/ρ₀|) Antuono {antuono:.2e}, \
             Molteni {molteni:.2e}, Fourtakas {fourtakas:.2e}"
        );
        assert!(
            molteni > 0.05,
            "Molteni's term must see the edges: {molteni}"
        );
        // f32 densities: ρ differences of a pair carry ~1e-4 ρ₀ · 1e-3 of rounding
        assert!(
            antuono < 2e-3 * molteni,
            "Antuono {antuono} vs Molteni {molteni}"
        );
        if sx != 0.0 {
            assert!(
                fourtakas > 0.05,
                "Fourtakas's term sees a horizontal gradient"
            );
        }
    }
}

/// The largest |dρ/dt| of the fluid particles within 2h of a wall, below a block
/// periodic in x and y with ρ = ρ₀ (1 + sz z) in the fluid and the wall alike (DBC, so
/// the wall keeps the densities set), scaled as in [`largest_rate`].
fn largest_rate_at_the_wall(with_boundary: bool, sz: f64) -> f64 {
    let dx = 0.1;
    let mut scheme = SchemeSpec::with_dx(dx);
    scheme.diffuse_with_boundary = with_boundary;
    let c = fluid_sph::Constants::new(&scheme, 1.0);
    let mut parts = Particles::default();
    let fluid = lattice([0.0; 3], [1.0, dx, 1.0], dx);
    add_points(&mut parts, &fluid, Kind::Fluid, &c, 0.0, 0.0);
    let wall = lattice([0.0, 0.0, -4.0 * dx], [1.0, dx, 0.0], dx);
    add_points(&mut parts, &wall, Kind::Wall, &c, 0.0, 0.0);
    for i in 0..parts.len() {
        parts.rho[i] = c.eos.rho0 * (1.0 + sz * parts.pos[i][2]);
    }
    let periodic = |axis, max| DomainCondition::Periodic {
        axis,
        min: 0.0,
        max,
    };
    let mut sim = Simulation::new(Setup {
        scheme: scheme.clone(),
        particles: parts,
        water_depth: 1.0,
        conditions: vec![periodic(Axis::X, 1.0), periodic(Axis::Y, dx)],
        damping: vec![],
        body: LinearBody::default(),
        domain: None,
    })
    .unwrap();
    let (_, drho) = sim.evaluate_rates().unwrap();
    let p = sim.particles();
    let support = 2.0 * scheme.h_coefficient * dx;
    let scale = 2.0 * scheme.delta * c.eos.c0 * c.eos.rho0 * sz.abs();
    (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid && p.pos[i][2] < support)
        .fold(0.0f64, |m, i| m.max(drho[i].abs() as f64))
        / scale
}

/// Fluid-only diffusion sums are cut at a wall, so a density gradient normal to it (the
/// dynamic pressure's on an accelerating hull) is diffused there; with
/// `diffuse_with_boundary` the wall's particles, which carry the same linear field,
/// complete the sum and the term vanishes at the wall as it does inside the fluid.
#[test]
fn diffusion_over_the_boundary_completes_the_sum_at_a_wall() {
    for sz in [0.01, -0.005] {
        let cut = largest_rate_at_the_wall(false, sz);
        let whole = largest_rate_at_the_wall(true, sz);
        eprintln!(
            "∂ρ/∂z / ρ₀ = {sz}: largest |dρ/dt| at the wall / (2δc₀ρ₀|∇ρ/ρ₀|) fluid only \
             {cut:.2e}, with the wall {whole:.2e}"
        );
        assert!(cut > 0.05, "the cut sum must diffuse the gradient: {cut}");
        // f32 densities round each pair's difference of about 1 kg/m³ to ~6e-5
        assert!(whole < 1e-2 * cut, "with the wall {whole} against {cut}");
    }
    let mut scheme = SchemeSpec::with_dx(0.1);
    scheme.diffuse_with_boundary = true;
    scheme.density_diffusion = DensityDiffusion::Antuono;
    let err = scheme.validate().unwrap_err().to_string();
    assert!(err.contains("fluid.diffuse_with_boundary"), "{err}");
}
