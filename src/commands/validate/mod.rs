//! `hydroelastic validate ...`: the validations against data no one here wrote, at
//! full resolution (their small versions are in the test suite).

use std::time::Instant;

use anyhow::{Context, Result};

use crate::commands::radiation::Parallel;
use crate::progress::Progress;
use coupling::decay_check::{DecayCheck, DecayCriteria, missed};
use fluid_sph::cases::{
    DamBreak, HydrostaticTank, KOSHIZUKA_OKA, Layout, MARTIN_MOYCE, front_time_lag, interpolate,
};
use fluid_sph::standing_wave::{StandingWave, WaveDecay};
use fluid_sph::{AtRest, Kind, Simulation};

mod decay;
mod heave;
mod tank;
mod wave;

pub use decay::*;
pub use heave::*;
pub use tank::*;
pub use wave::*;

/// How a validation's layout is named in its output.
pub(super) fn layout_name(layout: Layout) -> String {
    match layout {
        Layout::Plane => "native 2-D".into(),
        Layout::Slab { layers } => format!("quasi-2-D periodic slab of {layers} layer(s)"),
        Layout::ThreeD { width, half } => format!(
            "3-D tank {width} m wide{}",
            if half {
                " (half, symmetry plane at y = 0)"
            } else {
                ""
            }
        ),
    }
}
