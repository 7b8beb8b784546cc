//! The circular section's particles: rings of body particles at R − (k + ½) dx with
//! mDBC ghost nodes mirrored radially across R, no fluid inside the circle, and the
//! counts `check` prints equal to the particles built, centred on the waterline or
//! submerged; a circle needs T = B/2 or T ≥ B + 2 dx and a 2-D section run. The box
//! section with rounded bilges: body particles round the arcs with radial ghosts, water
//! where the corner was, and a radius that fits the section.

use coupling::{BoxHull, SectionShape, TankDesign, TankLayout};
use fluid_sph::{Dimensions, Kind, SchemeSpec};
use modes::{DisplacementModel, Mode};

fn hull(section: SectionShape, draft: f64) -> BoxHull {
    BoxHull {
        length: 1.0,
        breadth: 2.0,
        depth: 2.0,
        draft,
        section,
        bilge_radius: 0.0,
    }
}

/// The error of laying out a 2-D section of `hull` (which must be refused).
fn section_refusal(hull: &BoxHull) -> String {
    TankLayout::section(hull, &design(), 2.5, 9.81, 0.25, 1, Dimensions::Three)
        .unwrap_err()
        .to_string()
}

fn design() -> TankDesign {
    TankDesign {
        half: false,
        ..TankDesign::with_depth(5.0)
    }
}

/// Builds the circle of keel depth `draft` and checks its rings, ghosts, fluid and
/// counts about the centre height `zc` it must have; returns the layout and the
/// highest fluid particle above the circle's top (none when it pierces the surface).
fn built_circle(draft: f64, zc: f64) -> (TankLayout, Option<f64>) {
    let dx = 0.25;
    let layout = TankLayout::section(
        &hull(SectionShape::Circle, draft),
        &design(),
        2.5,
        9.81,
        dx,
        1,
        Dimensions::Three,
    )
    .unwrap();
    let scheme = SchemeSpec::with_dx(dx);
    let heave = Mode::heave(1.0);
    let setup = layout
        .build(
            &scheme,
            std::slice::from_ref(&heave),
            std::slice::from_ref(&heave),
            DisplacementModel::Vertical,
        )
        .unwrap();
    let p = &setup.particles;
    let r_hull = 1.0;
    let mut rings = [0usize; 2];
    let mut above: Option<f64> = None;
    for i in 0..p.len() {
        let r = p.pos[i][0].hypot(p.pos[i][2] - zc);
        match p.kind[i] {
            Kind::Body => {
                let k = ((r_hull - r) / dx - 0.5).round();
                assert!(
                    (r - (r_hull - (k + 0.5) * dx)).abs() < 1e-12,
                    "body at r = {r}"
                );
                assert!(p.pos[i][0] > 0.0, "body particle on or behind the mirror");
                rings[k as usize] += 1;
                // the ghost node lies on the same ray, as far outside R as the point is inside
                let g = [
                    p.pos[i][0] + p.ghost[i][0],
                    p.pos[i][2] - zc + p.ghost[i][2],
                ];
                let rg = g[0].hypot(g[1]);
                assert!((rg - (2.0 * r_hull - r)).abs() < 1e-12, "ghost at {rg}");
                let cross = p.pos[i][0] * g[1] - (p.pos[i][2] - zc) * g[0];
                assert!(cross.abs() < 1e-12);
            }
            Kind::Fluid => {
                assert!(r > r_hull + 0.25 * dx, "fluid inside the hull, r = {r}");
                if p.pos[i][0] < dx && p.pos[i][2] > zc {
                    above = Some(above.unwrap_or(f64::MIN).max(p.pos[i][2]));
                }
            }
            _ => {}
        }
    }
    // arc spacing about dx on each ring of the half circle: round(π r / dx)
    assert_eq!(rings, [11, 8]);
    // `check`'s counts are the particles built
    let (fluid, walls, body) = layout.particle_counts();
    let count = |k: Kind| (0..p.len()).filter(|&i| p.kind[i] == k).count();
    assert_eq!((fluid, body), (count(Kind::Fluid), count(Kind::Body)));
    assert_eq!(walls, count(Kind::Wall));
    (layout, above)
}

#[test]
fn a_circular_section_is_rings_of_body_particles_with_radial_ghosts() {
    // centred on the waterline of the 5 m tank
    let (layout, above) = built_circle(1.0, 5.0);
    assert!(
        above.is_none(),
        "fluid above the half-immersed circle: {above:?}"
    );
    assert!(!layout.is_submerged_circle());
    // the waterplane is the circle's diameter
    assert_eq!(layout.waterplane(), (1.0, 2.0));
}

#[test]
fn a_submerged_circle_has_water_over_it_and_no_waterplane() {
    // keel 4 m deep in 5 m of water: centre 2 m above the tank bottom, top 2 m under
    let (layout, above) = built_circle(4.0, 2.0);
    assert!(layout.is_submerged_circle());
    let top = above.expect("fluid over the submerged circle");
    assert!(
        (top - (5.0 - 0.125)).abs() < 1e-9,
        "highest fluid over it at {top}"
    );
    assert_eq!(layout.waterplane(), (1.0, 0.0));
    // a circle neither half-immersed nor 2 dx under the water is refused
    let e = section_refusal(&hull(SectionShape::Circle, 2.2));
    assert!(e.contains("hull.draft") && e.contains("submerged"), "{e}");
}

#[test]
fn a_circle_off_the_waterline_or_in_a_barge_run_is_refused_naming_the_key() {
    let e = section_refusal(&hull(SectionShape::Circle, 0.8));
    assert!(e.contains("hull.draft"), "{e}");
    let e = TankLayout::barge(&hull(SectionShape::Circle, 1.0), &design(), 2.5, 9.81, 0.25)
        .unwrap_err()
        .to_string();
    assert!(e.contains("hull.section"), "{e}");
    let mut low = hull(SectionShape::Circle, 1.0);
    low.depth = 1.5;
    let e = section_refusal(&low);
    assert!(e.contains("hull.depth"), "{e}");
}

fn rounded(radius: f64) -> BoxHull {
    BoxHull {
        bilge_radius: radius,
        ..hull(SectionShape::Box, 1.0)
    }
}

#[test]
fn a_rounded_bilge_bends_the_shell_and_lets_the_water_in_to_it() {
    let dx = 0.25;
    let build = |h: &BoxHull| {
        let layout =
            TankLayout::section(h, &design(), 2.5, 9.81, dx, 1, Dimensions::Three).unwrap();
        let heave = Mode::heave(1.0);
        let setup = layout
            .build(
                &SchemeSpec::with_dx(dx),
                std::slice::from_ref(&heave),
                std::slice::from_ref(&heave),
                DisplacementModel::Vertical,
            )
            .unwrap();
        (layout, setup.particles)
    };
    let (sharp_layout, sharp) = build(&rounded(0.0));
    let (layout, p) = build(&rounded(0.5));
    let keel = layout.hull_lo[2];
    let (xc, zc) = (1.0 - 0.5, keel + 0.5);
    let count =
        |p: &fluid_sph::Particles, k: Kind| (0..p.len()).filter(|&i| p.kind[i] == k).count();
    let mut arc = 0;
    for i in 0..p.len() {
        let [x, _, z] = p.pos[i];
        let in_bilge = x > xc && z < zc;
        let r = (x - xc).hypot(z - zc);
        match p.kind[i] {
            Kind::Fluid if in_bilge => {
                assert!(r > 0.5 + 0.25 * dx, "fluid inside the bilge at r = {r}")
            }
            Kind::Body if in_bilge => {
                arc += 1;
                let g = (x + p.ghost[i][0] - xc).hypot(z + p.ghost[i][2] - zc);
                assert!(
                    ((g - 0.5) - (0.5 - r)).abs() < 1e-12,
                    "ghost {g} not the mirror of r = {r}"
                );
            }
            _ => {}
        }
    }
    assert!(arc > 0, "no body particle on the bilge arcs");
    // the rounded corner, (1 − π/4) r² = 0.054 m², is water now, not hull
    let sharp_fluid = count(&sharp, Kind::Fluid);
    assert!(
        count(&p, Kind::Fluid) >= sharp_fluid,
        "fluid lost at the bilge"
    );
    let (fluid, walls, body) = layout.particle_counts();
    assert_eq!(
        (fluid, walls, body),
        (
            count(&p, Kind::Fluid),
            count(&p, Kind::Wall),
            count(&p, Kind::Body)
        )
    );
    // a bilge radius of 0 is the sharp box, whose counts `check` also prints
    assert_eq!(sharp_layout.particle_counts().0, sharp_fluid);
    assert_eq!(layout.waterplane(), sharp_layout.waterplane());
}

#[test]
fn a_bilge_radius_too_large_on_a_circle_or_on_a_barge_is_refused_naming_the_key() {
    for (h, why) in [
        (rounded(1.25), "half breadth"),
        (rounded(-0.1), "≥ 0"),
        (
            BoxHull {
                bilge_radius: 0.25,
                ..hull(SectionShape::Circle, 1.0)
            },
            "no bilges",
        ),
    ] {
        let e = section_refusal(&h);
        assert!(e.contains("hull.bilge_radius") && e.contains(why), "{e}");
    }
    let e = TankLayout::barge(&rounded(0.5), &design(), 2.5, 9.81, 0.25)
        .unwrap_err()
        .to_string();
    assert!(e.contains("hull.bilge_radius") && e.contains("2-D"), "{e}");
}
