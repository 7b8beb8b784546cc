//! Kernel consistency and the conservation properties of the pair terms.
#![allow(clippy::needless_range_loop)]

use fluid_sph::kernel::Wendland;
use fluid_sph::setup::{add_points, lattice};
use fluid_sph::{AtRest, Kind, LinearBody, Particles, SchemeSpec, Setup, Simulation};

fn lattice_kernel_sum(coef: f64) -> f64 {
    let dx = 0.1;
    let k = Wendland::new(coef * dx);
    let pts = lattice([-1.0; 3], [1.0; 3], dx);
    let centre = [0.05, 0.05, 0.05]; // a lattice point
    pts.iter()
        .map(|p| {
            let r = ((p[0] - centre[0]).powi(2)
                + (p[1] - centre[1]).powi(2)
                + (p[2] - centre[2]).powi(2))
            .sqrt();
            dx * dx * dx * k.w(r)
        })
        .sum()
}

/// Zeroth-moment consistency Σ_j V_j W_ij = 1 at an interior point of a cubic lattice.
///
/// The quintic Wendland kernel meets 1e-3 from h = 2 dx (5.5e-4 there); at the paper's
/// h = 1.3 dx the lattice sum is 1.0095 and at the bench's h = √3 dx 1.0018, whatever the
/// implementation (it is a property of the kernel on this lattice). The solver's density
/// comes from the continuity equation, not from this sum, so it does not bias pressure.
#[test]
fn kernel_sum_is_one_on_an_interior_lattice_point() {
    let s2 = lattice_kernel_sum(2.0);
    assert!((s2 - 1.0).abs() < 1e-3, "h = 2 dx: Σ V W = {s2}");
    let s13 = lattice_kernel_sum(1.3);
    assert!((s13 - 1.0).abs() < 1e-2, "h = 1.3 dx: Σ V W = {s13}");
    // the error falls as the kernel spans more particles
    let errs: Vec<f64> = [1.3, 1.5, 3f64.sqrt(), 2.0]
        .iter()
        .map(|&c| (lattice_kernel_sum(c) - 1.0).abs())
        .collect();
    assert!(errs.windows(2).all(|w| w[1] < w[0]), "{errs:?}");
}

/// ∇_i W_ij = −∇_j W_ji: F(r) depends on |r| only, and ∇_i W_ij = r_ij F.
#[test]
fn kernel_gradient_is_antisymmetric() {
    let k = Wendland::new(0.13);
    let (a, b) = ([0.3, -0.1, 0.2], [0.25, -0.02, 0.27]);
    let r = |p: [f64; 3], q: [f64; 3]| [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
    let n = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let (rab, rba) = (r(a, b), r(b, a));
    for c in 0..3 {
        let gi = rab[c] * k.gradient_factor(n(rab));
        let gj = rba[c] * k.gradient_factor(n(rba));
        assert_eq!(gi, -gj);
    }
}

/// A pseudo-random number in [0, 1) (xorshift), so tests are reproducible without a crate.
fn rand(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// Fluid particles on a lattice from the origin to `hi`, each moved by up to ±0.1 dx.
fn jittered_fluid(c: &fluid_sph::Constants, hi: [f64; 3], dx: f64, seed: &mut u64) -> Particles {
    let mut parts = Particles::default();
    let pts = lattice([0.0; 3], hi, dx);
    add_points(&mut parts, &pts, Kind::Fluid, c, 0.0, 0.0);
    for p in parts.pos.iter_mut() {
        for x in p.iter_mut() {
            *x += 0.2 * dx * (rand(seed) - 0.5);
        }
    }
    parts
}

/// A simulation of `parts` with no domain conditions or damping.
fn simulation(scheme: SchemeSpec, particles: Particles, body: LinearBody) -> Simulation {
    Simulation::new(Setup {
        scheme,
        particles,
        water_depth: 1.0,
        conditions: vec![],
        damping: vec![],
        body,
        domain: None,
    })
    .unwrap()
}

fn isolated_block() -> Simulation {
    let dx = 0.05;
    let scheme = SchemeSpec::with_dx(dx);
    let c = fluid_sph::Constants::new(&scheme, 1.0);
    let mut s = 12345u64;
    let mut parts = jittered_fluid(&c, [0.6, 0.5, 0.4], dx, &mut s);
    for i in 0..parts.len() {
        for a in 0..3 {
            parts.vel[i][a] = rand(&mut s) - 0.5;
        }
        parts.rho[i] = 1000.0 * (1.0 + 0.02 * (rand(&mut s) - 0.5));
    }
    simulation(scheme, parts, LinearBody::default())
}

/// The pair forces are equal and opposite and central, so an isolated block keeps its
/// linear and angular momentum: Σ m a and Σ x × m a vanish to f32 round-off of Σ |m a|.
#[test]
fn pair_forces_conserve_linear_and_angular_momentum() {
    let mut sim = isolated_block();
    let (acc, _) = sim.evaluate_rates().unwrap();
    let p = sim.particles();
    let mut lin = [0.0f64; 3];
    let mut ang = [0.0f64; 3];
    let mut scale = 0.0f64;
    let mut scale_ang = 0.0f64;
    for i in 0..p.len() {
        let f = [
            p.mass[i] * acc[i][0] as f64,
            p.mass[i] * acc[i][1] as f64,
            p.mass[i] * acc[i][2] as f64,
        ];
        let x = p.pos[i];
        let t = [
            x[1] * f[2] - x[2] * f[1],
            x[2] * f[0] - x[0] * f[2],
            x[0] * f[1] - x[1] * f[0],
        ];
        for a in 0..3 {
            lin[a] += f[a];
            ang[a] += t[a];
        }
        scale += (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        scale_ang += (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    }
    for a in 0..3 {
        assert!(
            lin[a].abs() < 1e-6 * scale,
            "linear momentum {a}: {:e} of {scale:e}",
            lin[a]
        );
        assert!(
            ang[a].abs() < 1e-6 * scale_ang,
            "angular momentum {a}: {:e} of {scale_ang:e}",
            ang[a]
        );
    }
    // and the step keeps total fluid momentum (no gravity in this block? gravity acts on
    // every particle equally: compare with m g t)
    let p0 = sim.particles().fluid_momentum();
    let mass: f64 = sim.particles().mass.iter().sum();
    let mut drv = AtRest(0);
    let mut t = 0.0;
    for _ in 0..5 {
        t += sim.step(&mut drv).unwrap().dt;
    }
    let p1 = sim.particles().fluid_momentum();
    let g = sim.scheme.gravity;
    let ref_mom = mass * 0.5; // velocities are O(0.5)
    assert!((p1[0] - p0[0]).abs() < 1e-5 * ref_mom);
    assert!((p1[1] - p0[1]).abs() < 1e-5 * ref_mom);
    assert!((p1[2] - p0[2] + mass * g * t).abs() < 1e-5 * ref_mom);
}

/// A fluid block at rest on a plate of body particles sliding along x, without gravity:
/// the only viscous pairs are fluid–body ones.
fn block_on_sliding_plate(alpha: f64, boundary_viscosity: f64) -> Simulation {
    let dx = 0.05;
    let mut scheme = SchemeSpec::with_dx(dx);
    scheme.gravity = 0.0;
    scheme.sound_speed = Some(10.0);
    scheme.alpha = alpha;
    scheme.boundary_viscosity = boundary_viscosity;
    let c = fluid_sph::Constants::new(&scheme, 1.0);
    let mut parts = jittered_fluid(&c, [0.5, 0.5, 0.3], dx, &mut 777u64);
    let plate = lattice([0.0, 0.0, -2.0 * dx], [0.5, 0.5, 0.0], dx);
    let first_body = parts.len();
    add_points(&mut parts, &plate, Kind::Body, &c, 0.0, 0.0);
    for i in first_body..parts.len() {
        parts.vel[i] = [0.3, 0.0, -0.05];
        parts.body[i] = (i - first_body) as u32;
    }
    let body = LinearBody {
        reference: plate,
        motion: vec![],
        projection: vec![],
    };
    simulation(scheme, parts, body)
}

/// `fluid.boundary_viscosity` scales the viscous terms of fluid–boundary pairs, from
/// both sides alike: at 0 every particle's rate is that of α = 0 (here the only viscous
/// pairs are fluid–body ones), and the viscous force it scales is linear in the factor
/// and equal and opposite between fluid and body, so total momentum is kept.
#[test]
fn boundary_viscosity_scales_the_fluid_boundary_viscous_pairs() {
    let rates = |alpha, f| {
        let mut sim = block_on_sliding_plate(alpha, f);
        let (acc, _) = sim.evaluate_rates().unwrap();
        let p = sim.particles();
        (acc, p.mass.clone(), p.kind.clone())
    };
    let (inviscid, mass, kind) = rates(0.0, 1.0);
    let (free_slip, ..) = rates(0.1, 0.0);
    let (full, ..) = rates(0.1, 1.0);
    let (half, ..) = rates(0.1, 0.5);
    let n = mass.len();
    for i in 0..n {
        assert_eq!(free_slip[i], inviscid[i], "particle {i}");
    }
    // the viscous part m Δa of each particle, and its total over the body
    let delta = |a: &[[f32; 3]]| -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| std::array::from_fn(|c| mass[i] * (a[i][c] - inviscid[i][c]) as f64))
            .collect()
    };
    let (d1, dh) = (delta(&full), delta(&half));
    let scale: f64 = d1.iter().map(|f| f[0].abs()).sum();
    assert!(scale > 0.0);
    let total: [f64; 3] = std::array::from_fn(|c| d1.iter().map(|f| f[c]).sum());
    for c in 0..3 {
        assert!(
            total[c].abs() < 1e-5 * scale,
            "viscous momentum {c}: {:e} of {scale:e}",
            total[c]
        );
    }
    let drag: f64 = (0..n)
        .filter(|&i| kind[i] == Kind::Body)
        .map(|i| d1[i][0])
        .sum();
    assert!(
        drag < -0.1 * scale,
        "the fluid at rest drags the plate back: {drag:e}"
    );
    for i in 0..n {
        for c in 0..3 {
            assert!(
                (dh[i][c] - 0.5 * d1[i][c]).abs() < 1e-3 * scale / n as f64 + 1e-4 * d1[i][c].abs(),
                "particle {i}, {c}: {} against half of {}",
                dh[i][c],
                d1[i][c]
            );
        }
    }
}
