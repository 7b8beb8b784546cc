//! One module per subcommand of the `hydroelastic` binary.

pub mod bench;
pub mod bench_section;
pub mod convergence;
pub mod coupled;
pub mod modes;
pub mod phase_average;
pub mod radiation;
pub mod simulate;
pub mod validate;

/// `check`'s line on the start's damped settling (`fluid.settling`), if the case has one.
pub(crate) fn settling_line(scheme: &fluid_sph::SchemeSpec) -> Option<String> {
    scheme.settling.map(|s| {
        format!(
            "settling: fluid velocities relaxed at {} 1/s (by exp(-{:.1}) in all) until t = {} s",
            s.rate,
            s.rate * s.time,
            s.time
        )
    })
}
