//! Position accuracy in large domains (the paper's tank is 500 m long at dx = 1 m).
//!
//! How: the state keeps positions in f64, so a step's displacement v·dt (1e-4 m here) is
//! added without loss anywhere in the tank (f32 has a spacing of 3e-5 m at 500 m). The
//! pair loop works in f32, but on offsets from each particle's cell corner, formed in
//! f64 and only then rounded, so a pair's separation carries the round-off of one cell
//! (≈ 2.6 m · 6e-8), not of the domain.
#![allow(clippy::needless_range_loop)]

use fluid_sph::setup::{add_points, lattice};
use fluid_sph::{AtRest, Constants, Kind, LinearBody, Particles, SchemeSpec, Setup, Simulation};

fn block(offset: [f64; 3], anchor: bool) -> Simulation {
    let dx = 1.0;
    let mut scheme = SchemeSpec::with_dx(dx);
    scheme.gravity = 0.0;
    scheme.sound_speed = Some(50.0);
    let c = Constants::new(&scheme, 30.0);
    let mut parts = Particles::default();
    let pts: Vec<[f64; 3]> = lattice([0.0; 3], [8.0, 7.0, 6.0], dx)
        .into_iter()
        .map(|p| [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]])
        .collect();
    add_points(&mut parts, &pts, Kind::Fluid, &c, 0.0, 0.0);
    for i in 0..parts.len() {
        let p = parts.pos[i];
        let (x, y, z) = (p[0] - offset[0], p[1] - offset[1], p[2] - offset[2]);
        parts.vel[i] = [
            0.3 * (0.7 * y).sin(),
            -0.2 * (0.5 * z).cos(),
            0.1 * (0.9 * x).sin(),
        ];
        parts.rho[i] = 1000.0 * (1.0 + 0.01 * (0.3 * x + 0.2 * y).sin());
    }
    if anchor {
        // a wall particle at the far corner of a 500 m × 400 m × 30 m tank stretches the
        // neighbour grid over the whole domain
        parts.push([0.0, 0.0, 0.0], 1000.0, 1000.0, Kind::Wall);
    }
    Simulation::new(Setup {
        scheme,
        particles: parts,
        water_depth: 30.0,
        conditions: vec![],
        damping: vec![],
        body: LinearBody::default(),
        domain: Some(fluid_sph::Bounds {
            lo: [-10.0; 3],
            hi: [600.0, 500.0, 100.0],
        }),
    })
    .unwrap()
}

fn rates_by_id(sim: &mut Simulation) -> Vec<[f32; 3]> {
    let (acc, _) = sim.evaluate_rates().unwrap();
    let p = sim.particles();
    let mut v: Vec<(u32, [f32; 3])> = (0..p.len())
        .filter(|&i| p.kind[i] == Kind::Fluid)
        .map(|i| (p.id[i], acc[i]))
        .collect();
    v.sort_by_key(|x| x.0);
    v.into_iter().map(|x| x.1).collect()
}

/// The same fluid block evaluated near the origin of the grid and at the far end of a
/// 500 m tank gives the same pair accelerations to f32 round-off of a cell.
#[test]
fn pair_terms_do_not_depend_on_where_in_the_tank() {
    let mut near = block([1.0, 1.0, 1.0], false);
    let mut far = block([491.0, 391.0, 23.0], true);
    let a = rates_by_id(&mut near);
    let b = rates_by_id(&mut far);
    let (mut d, mut n) = (0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(&b) {
        for k in 0..3 {
            d += (x[k] as f64 - y[k] as f64).powi(2);
            n += (x[k] as f64).powi(2);
        }
    }
    let rel = (d / n).sqrt();
    println!("relative rms difference of accelerations, origin vs 500 m: {rel:.2e}");
    assert!(rel < 2e-6, "{rel:e}");
}

/// A free block drifting at 1 m/s through x = 500 m: after 200 steps of 5.2 ms its
/// centre has moved v t to 1e-6 of t (1e-11 m measured), where f32 positions would
/// round every 5.2 mm step to a multiple of their 3e-5 m spacing.
#[test]
fn positions_keep_small_increments_far_from_the_origin() {
    let mut sim = block([495.0, 300.0, 20.0], false);
    let n = sim.particles().len();
    let mut parts = sim.particles().clone();
    for i in 0..n {
        parts.vel[i] = [1.0, 0.0, 0.0];
        parts.rho[i] = 1000.0;
    }
    let x0: Vec<f64> = parts.pos.iter().map(|p| p[0]).collect();
    let ids = parts.id.clone();
    sim.restore(parts, 0.0, 0).unwrap();
    let mut drv = AtRest(0);
    for _ in 0..200 {
        sim.step(&mut drv).unwrap();
    }
    let t = sim.time();
    let p = sim.particles();
    // the block is uniform at rest relative to itself: only the outermost particles feel
    // the free surface; the centre particle drifts at exactly 1 m/s
    let centre = (0..n).min_by(|&a, &b| {
        let d = |i: usize| {
            (p.pos[i][1] - 303.5).powi(2)
                + (p.pos[i][2] - 23.0).powi(2)
                + (p.pos[i][0] - 499.0 - t).powi(2)
        };
        d(a).total_cmp(&d(b))
    });
    let i = centre.unwrap();
    let start = x0[ids.iter().position(|&id| id == p.id[i]).unwrap()];
    let moved = p.pos[i][0] - start;
    println!("t = {t:.6} s: moved {moved:.12} m, v t = {t:.12} m");
    assert!(
        (moved - t).abs() < 1e-6 * t.max(1.0),
        "moved {moved} in {t} s"
    );
    assert!(t > 0.05);
}
