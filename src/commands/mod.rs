//! One module per subcommand of the `hydroelastic` binary.

pub mod bench;
pub mod coupled;
pub mod modes;
pub mod phase_average;
pub mod radiation;
pub mod simulate;
pub mod validate;
