//! `check`: a radiation case's derived parameters, estimates and problems, printed.

use super::*;
use coupling::consistency::draft_problem;
use fluid_sph::cost::RunEstimate;

/// Roughness of the hull's lattice wall above which its rubbing dominates the force
/// damping (the submerged circle: 8.9 × potential flow's at 4.4e-3, 3.2 × at 8.0e-5;
/// docs/notes/2026-12-16-boundary-roughness.md).
pub(super) const ROUGHNESS_WARNING: f64 = 1e-3;

/// A line for `check`: the reference table's size and what of it matches the case.
pub(super) fn describe_reference(r: &crate::case::LoadedReference) -> String {
    let what = if r.checked_keys.is_empty() {
        format!(
            "it names no hull (no `{}` line), so nothing of it was compared with the case",
            crate::case::RECORD_PREFIX
        )
    } else {
        format!("computed for this case's {}", r.checked_keys.join(", "))
    };
    let depth = match r.depth {
        Some(crate::case::ReferenceDepth::Deep) => format!(
            "; in deep water, as every job's tank is (tanh kd ≥ {})",
            crate::case::DEEP_WATER_TANH
        ),
        Some(crate::case::ReferenceDepth::Finite(d)) => {
            format!("; in water {d} m deep, as every job's tank is")
        }
        None => String::new(),
    };
    let depth = match (r.jobs_by_row_depth, r.depth.is_some()) {
        ((0, _), true) => depth,
        ((0, _), false) => {
            "; it names no depth (radiation.depth, or a depth column), so the jobs' depths were not compared"
                .to_string()
        }
        ((n, jobs), _) if n == jobs => {
            "; every job's tank has the depth its rows name at the job's frequency (depth column, or a dataset's water_depth)"
                .to_string()
        }
        ((n, jobs), has_record) => format!(
            "; {n} of {jobs} jobs have the depth its rows name at their frequency (depth column, or a dataset's water_depth){}",
            if has_record {
                ", the others the radiation.depth of its record line".to_string()
            } else {
                ", it has no rows at the others' frequencies".to_string()
            }
        ),
    };
    format!(
        "reference {}: {} rows, {what}{depth}",
        r.path.display(),
        r.rows.len()
    )
}

/// `check`'s line on how rough the hull's particle surface is for this h/dx
/// ([`fluid_sph::roughness`]), with a warning where it inflates the force damping.
pub(super) fn describe_wall_roughness(h_coefficient: f64, layers: usize) -> String {
    let r = fluid_sph::roughness::lattice_wall_roughness(h_coefficient, layers);
    let mut line = format!(
        "wall roughness at h = {h_coefficient} dx: {r:.1e} (largest tangential over normal force on a particle sliding along a lattice wall)"
    );
    if r > ROUGHNESS_WARNING {
        line.push_str(&format!(
            "\n  warning: above {ROUGHNESS_WARNING:e} the fluid pressed against the hull rubs on it (the submerged circle's force damping: 8.9 times potential flow's at h = 1.3 dx, 3.2 times at 2 dx; docs/notes/2026-12-16-boundary-roughness.md); fluid.h_coefficient = 2.0 gives {:.1e}",
            fluid_sph::roughness::lattice_wall_roughness(2.0, layers)
        ));
    }
    line
}

/// `check`'s warning where the walls and the hull are more than one particle spacing
/// thinner than the kernel's reach 2h: a fluid particle at the wall then has part of
/// its support empty behind it, and the wall's push on it is short of what holds it off
/// (with mDBC at h = 2 dx and 2 layers the default case lost a fluid particle through
/// the tank floor within 2 s; with 4 layers it runs).
pub(super) fn describe_thin_walls(h_coefficient: f64, layers: usize) -> Option<String> {
    let reach = 2.0 * h_coefficient;
    (layers as f64 + 1.0 < reach - 1e-9).then(|| {
        format!(
            "warning: radiation.tank.layers = {layers} boundary layers are thinner than the kernel's reach 2h = {reach} dx by more than a spacing; a fluid particle at a wall sees past them ({} layers fill it)",
            (reach - 1e-9).ceil() as usize
        )
    })
}

/// Particles over the draft below which `check` warns that the added mass is off.
pub(super) const COARSE_DRAFT_PARTICLES: f64 = 4.0;

/// `check`'s warning where the draft holds fewer than [`COARSE_DRAFT_PARTICLES`]
/// particle spacings: measured on the heaving rectangle B/T = 2 with mDBC at h = 2 dx,
/// a' is 16–25 % high at T/3, 6–9 % at T/4 and within 2 % at T/5 (docs/notes/
/// 2026-12-16-rectangle-mdbc.md).
pub(super) fn describe_coarse_draft(draft: f64, dx: f64) -> Option<String> {
    let across = draft / dx;
    (across < COARSE_DRAFT_PARTICLES - 1e-9).then(|| {
        format!(
            "warning: {across:.1} particle spacings over the draft: the heaving rectangle's added mass is 16-25 % high at 3 with mDBC at h = 2 dx (6-9 % at 4, within 2 % from 5 on; docs/notes/2026-12-16-rectangle-mdbc.md); fluid.dx = {:.4} m gives 5",
            draft / 5.0
        )
    })
}

/// `hydroelastic check <case>`: the derived parameters of every job, and the case's
/// inconsistencies as errors.
pub fn check(case: &Case) -> Result<()> {
    let rc = coupling::radiation_case::from_case(case)?;
    if let Some(d) = &case.description {
        println!("{d}");
    }
    let dx = rc.scheme.dx;
    let h = rc.scheme.h_coefficient * dx;
    let space = match (rc.spec.section_layers, rc.scheme.dimensions().is_planar()) {
        (Some(_), true) => "a 2-D section in native 2-D (fluid.dimensions = 2)".to_string(),
        (Some(n), false) => format!(
            "a 2-D section as a quasi-2-D periodic slab of {n} layer(s) (fluid.dimensions = 3)"
        ),
        (None, _) => "in 3-D".to_string(),
    };
    println!(
        "{}: {space}, dx = {dx} m, h = {h:.4} m, {} modes ({}), {} jobs",
        rc.name,
        rc.modes.len(),
        rc.modes
            .iter()
            .map(|m| m.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        rc.jobs().len()
    );
    if let Some(line) = crate::commands::settling_line(&rc.scheme) {
        println!("{line}");
    }
    if let Some(p) = draft_problem(&rc) {
        bail!("{p}");
    }
    println!(
        "{:<14} {:>8} {:>7} {:>6} {:>7} {:>9} {:>9} {:>8} {:>9} {:>9} {:>8} {:>10} {:>9}  steady window (s)",
        "job",
        "λ (m)",
        "depth",
        "draft",
        "c0",
        "tank x",
        "tank y",
        "fluid",
        "walls+body",
        "dt (s)",
        "steps",
        "memory",
        "est. time"
    );
    let mut problems = Vec::new();
    let mut rates = Rates::new(&rc.scheme);
    let mut deepest = 0.0f64;
    for job in rc.jobs() {
        let run = rc.run_for(&job)?;
        let l = &run.layout;
        deepest = deepest.max(l.depth);
        let (nf, nw, nb) = l.particle_counts();
        let n = nf + nw + nb;
        let e = RunEstimate::new(
            &rc.scheme,
            l.depth,
            n,
            run.duration,
            rates.of(l.space()).as_ref(),
        );
        let (c0, dt, steps, mem, secs) = (e.c0, e.dt, e.steps, e.memory, e.seconds);
        println!(
            "{:<14} {:>8.2} {:>7.2} {:>6.2} {:>7.1} {:>9.1} {:>9.1} {:>8} {:>9} {:>9.2e} {:>8.0} {:>9.1}M {:>9}  {:.1}–{:.1} ({:.1} periods)",
            job.folder(),
            l.wavelength,
            l.depth,
            l.draft,
            c0,
            l.tank_hi[0] - l.tank_lo[0],
            l.tank_hi[1] - l.tank_lo[1],
            nf,
            nw + nb,
            dt,
            steps,
            mem / 1e6,
            secs.map_or("unknown".into(), crate::progress::human_duration),
            run.steady.0,
            run.steady.1,
            (run.steady.1 - run.steady.0) / job.period()
        );
        let (job_problems, warnings) = job_consistency(&rc, &job, &run);
        problems.extend(job_problems);
        for w in warnings {
            println!("  warning: {w}");
        }
        if let Some(spec) = &rc.spec.phase_average {
            let pa = coupling::phase_average::PhaseAverage::of_run(spec, &run);
            println!(
                "  phase average: {} phases, {} × {} nodes {:.4} m apart, about {:.0} samples a phase over the steady window",
                pa.phases,
                pa.xs.len(),
                pa.zs.len(),
                pa.xs.get(1).map_or(0.0, |x| x - pa.xs[0]),
                ((run.steady.1 - run.steady.0) / job.period()).floor()
            );
        }
        if (l.draft - rc.hull.draft).abs() > 1e-9 {
            println!(
                "  note: the draft {} m is rounded to {} m on the particle lattice",
                rc.hull.draft, l.draft
            );
        }
    }
    for line in rates.describe() {
        println!("{line}");
    }
    if let Some(w) = rc.scheme.fixed_step_warning(deepest) {
        println!("{w}");
    }
    println!(
        "{}",
        fluid_sph::gpu::resident::describe_gpu_form(&rc.scheme)
    );
    if let Some(gpus) = fluid_sph::gpu::describe_gpus(rc.scheme.backend) {
        println!("{gpus}");
    }
    if let Some(r) = &case.reference {
        match r.load(case, &wamit_modes_of(&rc), rc.density, &job_depths(&rc)) {
            Ok(loaded) => println!("{}", describe_reference(&loaded)),
            // one of the case's problems, listed with the others rather than before them
            Err(e) => problems.push(format!("{e:#}")),
        }
    }
    println!(
        "{}",
        describe_wall_roughness(rc.scheme.h_coefficient, rc.spec.tank.layers)
    );
    if let Some(w) = describe_thin_walls(rc.scheme.h_coefficient, rc.spec.tank.layers) {
        println!("{w}");
    }
    if !rc.hull.is_submerged()
        && let Some(w) = describe_coarse_draft(rc.hull.draft, dx)
    {
        println!("{w}");
    }
    if problems.is_empty() {
        println!("the case is consistent");
        Ok(())
    } else {
        bail!("the case is inconsistent:\n  {}", problems.join("\n  "))
    }
}
