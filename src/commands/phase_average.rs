//! The phase-averaged flow's outputs (`[radiation.phase_average]`; its sums are kept
//! as the run goes by `coupling::phase_average`): at the end of the run
//! `phase_average.csv`, one vorticity map per phase
//! (`phase_average/vorticity_<k>.png`) and, with 3 phases or more, maps of the
//! vorticity's steady part and of its first harmonic's amplitude are written.

use std::path::Path;

use anyhow::{Context, Result};
use coupling::phase_average::{PhaseAverage, VorticityParts};
use coupling::{SectionShape, TankLayout};

use crate::plot::{FieldMap, write_field};

/// One row of `phase_average.csv`.
#[derive(serde::Serialize)]
struct Row {
    phase: usize,
    /// ω(t − t_s) in degrees.
    phase_deg: f64,
    x: f64,
    z: f64,
    u: Option<f64>,
    w: Option<f64>,
    vorticity: Option<f64>,
    samples: u32,
}

/// Writes `phase_average.csv` (every phase and node: mean u, w and the vorticity, empty
/// where the node was not in the fluid) and a vorticity map per phase, all on one
/// colour scale (the 99th percentile of |ω| over the phases, so a few noisy nodes do
/// not wash the maps out).
pub fn write_outputs(pa: &PhaseAverage, layout: &TankLayout, dir: &Path) -> Result<()> {
    let path = dir.join("phase_average.csv");
    let mut w = csv::Writer::from_path(&path).with_context(|| path.display().to_string())?;
    let nx = pa.xs.len();
    // per phase: the mean (u, w) and the vorticity at every node
    type Field = (Vec<Option<(f64, f64)>>, Vec<Option<f64>>);
    let fields: Vec<Field> = (0..pa.phases)
        .map(|k| {
            let mean = pa.mean(k);
            let vorticity = pa.vorticity_of(&mean);
            (mean, vorticity)
        })
        .collect();
    for (k, (mean, vort)) in fields.iter().enumerate() {
        for (i, (m, v)) in mean.iter().zip(vort).enumerate() {
            w.serialize(Row {
                phase: k,
                phase_deg: 360.0 * k as f64 / pa.phases as f64,
                x: pa.xs[i % nx],
                z: pa.zs[i / nx],
                u: m.map(|m| m.0),
                w: m.map(|m| m.1),
                vorticity: *v,
                samples: pa.samples[k],
            })?;
        }
    }
    w.flush()?;
    let mut all: Vec<f64> = fields
        .iter()
        .flat_map(|(_, v)| v.iter().flatten().map(|x| x.abs()))
        .collect();
    if all.is_empty() {
        return Ok(());
    }
    all.sort_by(f64::total_cmp);
    let scale = all[((all.len() - 1) as f64 * 0.99) as usize].max(1e-12);
    let maps = dir.join("phase_average");
    std::fs::create_dir_all(&maps)
        .with_context(|| format!("cannot create the folder {}", &maps.display()))?;
    let map = |name: String, title: String, values: Vec<Option<f64>>| {
        write_field(
            &maps.join(name),
            &FieldMap {
                title,
                xs: pa.xs.clone(),
                zs: pa.zs.clone(),
                values,
                scale,
                outline: section_outline(layout),
            },
        )
    };
    for (k, (_, vort)) in fields.iter().enumerate() {
        map(
            format!("vorticity_{k}.png"),
            format!(
                "vorticity at phase {:.0}° ({} periods), ±{scale:.3} 1/s",
                360.0 * k as f64 / pa.phases as f64,
                pa.samples[k]
            ),
            vort.clone(),
        )?;
    }
    // what stays and what oscillates, on the same scale
    let by_phase: Vec<&[Option<f64>]> = fields.iter().map(|(_, v)| v.as_slice()).collect();
    if let Some(parts) = VorticityParts::of(&by_phase) {
        map(
            "vorticity_steady.png".into(),
            format!("vorticity, mean over the phases, ±{scale:.3} 1/s"),
            parts.steady,
        )?;
        map(
            "vorticity_first_harmonic.png".into(),
            format!("vorticity, first harmonic's amplitude, 0-{scale:.3} 1/s"),
            parts.first_harmonic,
        )?;
    }
    Ok(())
}

/// The half section at rest, from the mirror plane: a box with its bilge rounded to
/// the layout's radius, or a circle.
fn section_outline(l: &TankLayout) -> Vec<(f64, f64)> {
    let (half, keel, deck) = (l.hull_hi[0], l.hull_lo[2], l.hull_hi[2]);
    let arc = |cx: f64, cz: f64, r: f64, from: f64, to: f64| -> Vec<(f64, f64)> {
        (0..=24)
            .map(|i| {
                let a = from + (to - from) * i as f64 / 24.0;
                (cx + r * a.cos(), cz + r * a.sin())
            })
            .collect()
    };
    use std::f64::consts::FRAC_PI_2;
    match l.section {
        SectionShape::Circle => {
            let mut p = vec![(0.0, keel + half)];
            p.extend(arc(0.0, keel + half, half, -FRAC_PI_2, FRAC_PI_2));
            p
        }
        SectionShape::Box => {
            let r = l.bilge_radius.min(half);
            let mut p = vec![(0.0, deck), (0.0, keel)];
            p.extend(arc(half - r, keel + r, r, -FRAC_PI_2, 0.0));
            p.push((half, deck));
            p
        }
    }
}
