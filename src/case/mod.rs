//! The TOML case file (`coupling::case`), and the property test that no mutation of a
//! shipped case makes a command panic.

pub use coupling::case::*;

#[cfg(test)]
mod mutation_tests;
