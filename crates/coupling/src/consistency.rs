//! What makes a job of a radiation case inconsistent before it runs: more motion than
//! the freeboard or draft allows, a steady window shorter than a period, a wave zone
//! that leaves the damping zone in the hull's near field, settling into the motion,
//! probes beyond the wave zone or in the near field, too few particles over the draft.
//! `check` lists these problems and `sweep` and `run` refuse them, through one function.

use crate::radiation::{Job, RadiationRun};
use crate::radiation_case::RadiationCase;

/// What makes one job of a case inconsistent (the problems `check` lists, and `sweep`
/// and `run` refuse: the motion's room, the steady window, the zones, settling, the
/// wave probes), and what it is warned of; the machine's memory is the caller's.
pub fn job_consistency(
    rc: &RadiationCase,
    job: &Job,
    run: &RadiationRun,
) -> (Vec<String>, Vec<String>) {
    let l = &run.layout;
    let (mut problems, mut warnings) = (Vec::new(), Vec::new());
    let max_disp = rc
        .modes
        .iter()
        .find(|m| m.name == job.mode)
        .map(|m| {
            (0..=100)
                .map(|i| m.w(m.length * i as f64 / 100.0).abs())
                .fold(0.0, f64::max)
        })
        .unwrap_or(1.0)
        * job.amplitude;
    // the room the motion has: freeboard and draft, or for a submerged circle the
    // water over its top
    let submerged = rc.hull.is_submerged();
    let room = if submerged {
        rc.hull.draft - rc.hull.breadth
    } else {
        (rc.hull.depth - rc.hull.draft).min(rc.hull.draft)
    };
    if max_disp >= room {
        problems.push(format!(
            "{}: amplitude {} gives {:.3} m of displacement, more than the {} ({:.3} m) (radiation.amplitude)",
            job.folder(),
            job.amplitude,
            max_disp,
            if submerged {
                "water over the submerged section's top"
            } else {
                "freeboard or draft"
            },
            room
        ));
    }
    if run.steady.1 - run.steady.0 < job.period() {
        problems.push(format!(
            "{}: the {} window {:.1}–{:.1} s is shorter than a period ({:.1} s): {}",
            job.folder(),
            if job.accept_short_tank { "analysis" } else { "steady" },
            run.steady.0,
            run.steady.1,
            job.period(),
            if job.accept_short_tank {
                "run longer (the override's duration) or shorten its ramp (ramp_periods)"
                    .to_string()
            } else {
                format!(
                    "reflections return at {:.1} s; enlarge radiation.tank.wave_zone or shorten the ramp",
                    run.reflection_time
                )
            }
        ));
    } else if !job.accept_short_tank && run.duration > run.steady.1 + 0.01 * job.period() {
        let unused = run.duration - run.steady.1;
        warnings.push(format!(
            "{}: the run lasts to {:.1} s, {unused:.1} s ({:.0} % of it) past the steady window's end at the return of waves reflected from the far walls ({:.1} s), which the analysis does not use: {} would end it there",
            job.folder(),
            run.duration,
            100.0 * unused / run.duration,
            run.reflection_time,
            if job.duration.is_some() {
                format!("an override duration of {:.1} s", run.reflection_time - run.motion.start)
            } else {
                format!("radiation.periods = {:.2}", (run.reflection_time - run.motion.start) / job.period())
            }
        ));
    } else if job.accept_short_tank && run.steady.1 > run.reflection_time {
        warnings.push(format!(
            "{}: the analysis window {:.1}–{:.1} s runs past the return of waves reflected from the far walls ({:.1} s), as the override's accept_short_tank allows; its coefficients are marked past_reflections",
            job.folder(),
            run.steady.0,
            run.steady.1,
            run.reflection_time
        ));
    }
    if l.damping_zone > 0.0 && l.wave_zone < 0.5 * l.wavelength {
        let near_field = format!(
            "{}: the wave zone ({:.1} m) is under half a wavelength ({:.1} m): the damping zone reaches into the near field of the hull",
            job.folder(),
            l.wave_zone,
            l.wavelength
        );
        if job.accept_short_tank {
            warnings.push(format!(
                "{near_field} (accepted by the override's accept_short_tank)"
            ));
        } else {
            problems.push(format!(
                "{near_field}; enlarge radiation.tank.wave_zone, or set accept_short_tank = true in this frequency's [[radiation.overrides]] to run it knowingly"
            ));
        }
    }
    if let Some(st) = rc.scheme.settling
        && st.time > run.motion.start + 1e-9
    {
        problems.push(format!(
            "{}: fluid.settling.time = {} s runs past the start of the motion at {:.2} s (radiation.settle_periods of {:.2} s periods): the damping would take energy from the radiated flow; end it before the motion or settle longer",
            job.folder(),
            st.time,
            run.motion.start,
            job.period()
        ));
    }
    // (the wave zone is snapped to the lattice, so a probe at its nominal end may lie
    // up to a spacing beyond it, where the damping has barely begun)
    for (i, &d) in rc.spec.wave_probes.iter().enumerate() {
        if d * l.wavelength > l.wave_zone + l.dx {
            problems.push(format!(
                "{}: wave probe radiation.wave_probes[{i}] = {d} λ ({:.2} m from the hull's side) lies beyond the wave zone ({:.2} m) by more than a particle spacing, in the damping zone or out of the water; bring it inside the wave zone",
                job.folder(),
                d * l.wavelength,
                l.wave_zone
            ));
        }
    }
    if rc.spec.section_layers.is_some() {
        for (i, &d) in rc.spec.wave_probes.iter().enumerate() {
            let left = crate::dispersion::near_field_fraction(
                d * l.wavelength,
                job.omega,
                l.depth,
                rc.scheme.gravity,
            );
            if left > NEAR_FIELD_WARNING {
                warnings.push(format!(
                    "{}: wave probe radiation.wave_probes[{i}] = {d} λ stands in the near field: the local flow there is still about {:.0} % of its size at the hull (1/(kx)² in deep water, exp(−k₁x) in this depth), and adds to the radiated wave it reads; a probe beyond about one wavelength reads the wave alone",
                    job.folder(),
                    100.0 * left
                ));
            }
        }
    }
    (problems, warnings)
}

/// Fewer than three particle spacings across the draft: no job of the case can
/// represent the hull (`check`, `sweep` and `run` refuse it alike).
pub fn draft_problem(rc: &RadiationCase) -> Option<String> {
    let dx = rc.scheme.dx;
    (rc.hull.draft / dx < 3.0).then(|| {
        format!(
            "fluid.dx = {dx} m is too coarse for the draft {} m: fewer than 3 particles across it",
            rc.hull.draft
        )
    })
}

/// The share of the local flow left at a wave probe above which `check` says the probe
/// stands in the near field ([`crate::dispersion::near_field_fraction`]).
pub const NEAR_FIELD_WARNING: f64 = 0.05;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::radiation_case::test_cases::rectangle;

    fn consistency(rc: &RadiationCase) -> (Vec<String>, Vec<String>) {
        let job = rc.jobs().remove(0);
        let run = rc.run_for(&job).expect("the job lays out");
        job_consistency(rc, &job, &run)
    }

    /// The default case is consistent; a probe in the damping zone, an amplitude past
    /// the freeboard and a draft of two spacings are each refused naming their key,
    /// and a probe at half a wavelength is warned of as standing in the near field.
    #[test]
    fn the_default_case_passes_and_each_fault_is_named() {
        let (problems, warnings) = consistency(&rectangle(0.25, 0.1, &[1.0]));
        assert!(
            problems.is_empty() && warnings.is_empty(),
            "{problems:?} {warnings:?}"
        );
        let (_, warnings) = consistency(&rectangle(0.25, 0.1, &[0.5]));
        assert!(
            warnings.iter().any(|w| w.contains("near field")),
            "{warnings:?}"
        );
        let (problems, _) = consistency(&rectangle(0.25, 0.1, &[2.5]));
        assert!(
            problems
                .iter()
                .any(|p| p.contains("radiation.wave_probes[0]")),
            "{problems:?}"
        );
        let (problems, _) = consistency(&rectangle(0.25, 1.2, &[1.0]));
        assert!(
            problems.iter().any(|p| p.contains("radiation.amplitude")),
            "{problems:?}"
        );
        assert_eq!(draft_problem(&rectangle(0.25, 0.1, &[1.0])), None);
        let coarse = draft_problem(&rectangle(0.5, 0.1, &[1.0])).expect("T/2 is refused");
        assert!(coarse.contains("fluid.dx = 0.5"), "{coarse}");
    }
}
