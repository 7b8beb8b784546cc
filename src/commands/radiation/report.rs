//! The records of a finished job (`result.json`): its coefficients, wave readings and energy budget, and their printing.

use super::*;

pub(super) fn print_report(r: &JobReport) {
    let j = &r.result.job;
    println!(
        "{} at ω = {} rad/s (q_a = {}): window {:.2}–{:.2} s, {} windows, {} particles, {} steps",
        j.mode,
        j.omega,
        j.amplitude,
        r.result.window.0,
        r.result.window.1,
        r.result.windows,
        r.particles,
        r.steps
    );
    println!(
        "  {:<8} {:>14} {:>12} {:>14} {:>12}",
        "force", "A_rs", "±spread", "B_rs", "±spread"
    );
    for c in &r.result.coefficients {
        println!(
            "  {:<8} {:>14.5e} {:>12.3e} {:>14.5e} {:>12.3e}",
            c.mode_s, c.added_mass, c.added_mass_spread, c.damping, c.damping_spread
        );
    }
    if let Some(e) = &r.energy {
        let d = e.artificial_viscosity + e.laminar_viscosity + e.density_diffusion;
        let rest = e.at_rest.map_or(String::new(), |b| {
            format!(", {b:.4e} W of it in the still tank")
        });
        println!(
            "  energy: the body puts {:.4e} W into the fluid; the scheme dissipates {d:.4e} W \
             (artificial viscosity {:.3e}, laminar {:.3e}, density diffusion {:.3e}){rest}",
            e.body_power, e.artificial_viscosity, e.laminar_viscosity, e.density_diffusion
        );
        if let Some(hydrostatic) = e.density_diffusion_hydrostatic {
            println!(
                "  energy: of the density diffusion's {:.3e} W, {hydrostatic:.3e} W is the still water's hydrostatic pressure working on the volume it moves between depths, {:.3e} W the motion's pressure field",
                e.density_diffusion,
                e.density_diffusion - hydrostatic
            );
        }
        if let Some(regions) = &e.regions {
            let parts: Vec<String> = REGIONS
                .iter()
                .zip(regions)
                .map(|(name, (v, d))| format!("{name} {v:.3e} + {d:.3e}"))
                .collect();
            println!(
                "  energy by region (viscous + the diffusion's motion part, W): {}",
                parts.join(", ")
            );
        }
        if let (Some(b), Some(w)) = (e.body_compression, e.wall_compression) {
            println!(
                "  energy: the body particles' own compression takes {b:.4e} W of the body's \
                 work, the walls' {w:.4e} W from the fluid"
            );
        }
        if let Some(at_rest) = &e.body_at_rest {
            let mut line = format!(
                "  energy, the motion's share (less {}): artificial viscosity {:.3e}, laminar \
                 {:.3e}, density diffusion {:.3e}",
                r.rest_run.as_deref().unwrap_or("the rest run"),
                e.artificial_viscosity - at_rest.artificial_viscosity,
                e.laminar_viscosity - at_rest.laminar_viscosity,
                e.density_diffusion - at_rest.density_diffusion,
            );
            if let (Some(b), Some(rb)) = (e.body_compression, at_rest.body_compression) {
                line += &format!(", the body's compression {:.3e}", b - rb);
            }
            if let (Some(w), Some(rw)) = (e.wall_compression, at_rest.wall_compression) {
                line += &format!(", the walls' {:.3e}", w - rw);
            }
            println!("{line} W");
        }
    }
    for w in &r.waves {
        match (w.amplitude_ratio, w.damping_from_waves) {
            (Some(ratio), Some(b)) => println!(
                "  wave probe at {} λ: ζ/η = {ratio:.4}, damping from radiated energy {b:.5e}",
                w.wavelengths
            ),
            (Some(ratio), None) => {
                println!("  wave probe at {} λ: ζ/η = {ratio:.4}", w.wavelengths)
            }
            (None, _) => println!(
                "  wave probe at {} λ: no free surface found over the steady window",
                w.wavelengths
            ),
        }
    }
}
