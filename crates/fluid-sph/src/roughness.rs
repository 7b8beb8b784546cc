//! How rough a wall of boundary particles is, as the kernel sees it.
//!
//! A fluid particle pressed against a plane lattice wall (DBC, §2.2) by a pressure P
//! feels the pair terms of eq. (7) from every wall particle within 2h. All of them
//! share the factor P_i/ρ_i² + P_j/ρ_j², so the force is that factor times Σ_j ∇W_ij.
//! Its normal part holds the particle off the wall; its tangential part vanishes only
//! directly above a wall particle and midway between two, and changes sign every
//! spacing. A particle that slides along the wall is thus pushed back and forth by a
//! force proportional to the pressure: a friction that grows with depth, which SPH
//! turns into particle noise and artificial-viscosity heat. This module measures its
//! size, the largest tangential force over the mean normal force, for a given h/dx.

use crate::kernel::Wendland;

/// Kernel-gradient sum −Σ_j ∇_i W_ij (tangential x, normal z) on a particle at `x`
/// along a plane wall of `layers` lattice layers of spacing 1 lying 1, 2, … below it;
/// the pressure force is this times the pair's pressure factor.
fn wall_push(kernel: &Wendland, x: f64, layers: usize) -> (f64, f64) {
    let reach = kernel.support().ceil() as i64 + 1;
    let (mut fx, mut fz) = (0.0, 0.0);
    for layer in 1..=layers {
        let z = layer as f64;
        for n in -reach..=reach {
            for m in -reach..=reach {
                let rx = x - n as f64;
                let ry = m as f64;
                let r = (rx * rx + ry * ry + z * z).sqrt();
                // ∇_i W_ij = (x_i − x_j) F(r)
                let f = kernel.gradient_factor(r);
                fx -= f * rx;
                fz -= f * z;
            }
        }
    }
    (fx, fz)
}

/// Largest tangential over mean normal kernel-gradient sum on a particle sliding one
/// spacing above a plane wall of `layers` lattice layers (spacing 1, infinite in x and
/// y), for smoothing length `h_over_dx` spacings.
///
/// The particle sits where the lattice puts the first fluid layer: half a spacing off
/// the wall's surface, so the wall layers lie 1, 2, … spacings below it. Its position
/// along x is sampled over one spacing.
pub fn lattice_wall_roughness(h_over_dx: f64, layers: usize) -> f64 {
    let kernel = Wendland::new(h_over_dx);
    const SAMPLES: usize = 64;
    let mut largest_tangential = 0.0f64;
    let mut normal_sum = 0.0;
    for s in 0..SAMPLES {
        let (fx, fz) = wall_push(&kernel, s as f64 / SAMPLES as f64, layers);
        largest_tangential = largest_tangential.max(fx.abs());
        normal_sum += fz;
    }
    largest_tangential / (normal_sum / SAMPLES as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wall_pushes_the_particle_away_and_is_smooth_only_for_a_wide_kernel() {
        // The normal force must point away from the wall (positive), else the ratio's
        // sign would mislead.
        for h in [1.3, 2.0] {
            let (_, fz) = wall_push(&Wendland::new(h), 0.25, 2);
            assert!(fz > 0.0, "h = {h} dx: {fz:e}");
        }
        let narrow = lattice_wall_roughness(1.3, 2);
        let wide = lattice_wall_roughness(2.0, 2);
        assert!(narrow > 1e-3, "h = 1.3 dx: {narrow:e}");
        assert!(wide < 2e-4, "h = 2 dx: {wide:e}");
        assert!(narrow > 20.0 * wide);
    }

    #[test]
    fn a_particle_directly_above_or_midway_between_wall_particles_feels_no_tangential_force() {
        // By symmetry; the sampled maximum is therefore a genuine modulation, not a
        // bias of the sum.
        let kernel = Wendland::new(1.3);
        for x in [0.0, 0.5] {
            let (fx, fz) = wall_push(&kernel, x, 2);
            assert!(fx.abs() < 1e-12 * fz, "x = {x}: {fx:e}");
        }
        // and off those points it does not vanish
        let (fx, fz) = wall_push(&kernel, 0.25, 2);
        assert!(fx.abs() > 1e-4 * fz, "{fx:e}");
    }
}
