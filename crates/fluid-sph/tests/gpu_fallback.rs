//! `auto` falls back to the CPU when wgpu finds no adapter. Its own test binary: it
//! restricts wgpu to a backend this platform lacks through `WGPU_BACKEND`, which must
//! happen before any other test asks for an adapter.

use fluid_sph::Simulation;
use fluid_sph::cases::{DamBreak, Layout};
use fluid_sph::gpu::Backend;

#[test]
fn auto_without_an_adapter_runs_on_the_cpu_and_gpu_says_why_not() {
    // SAFETY: the only test of this binary, run before any thread reads the variable.
    unsafe { std::env::set_var("WGPU_BACKEND", "dx12") };
    let db = DamBreak::koshizuka_oka(10, Layout::Slab { layers: 1 });
    let mut setup = db.setup(db.scheme());
    setup.scheme.backend = Backend::Auto;
    let sim = Simulation::new(setup.clone()).unwrap();
    assert!(
        sim.backend_name().starts_with("cpu"),
        "{}",
        sim.backend_name()
    );
    setup.scheme.backend = Backend::Gpu;
    let err = Simulation::new(setup)
        .err()
        .expect("no adapter")
        .to_string();
    assert!(
        err.contains("backend") && err.contains("no GPU adapter"),
        "{err}"
    );
}
