#!/usr/bin/env python3
"""Potential-flow heave added mass and damping per metre of a 2-D section, for the
`[reference]` CSV of a section case.

The section (a box B x T, a circle of diameter B centred on the waterline, or a circle
submerged with its keel at depth T > B) is
modelled as a long strip (default 40 m) with Capytaine's 3-D panel method in infinite
depth, with an irregular-frequency lid; the end effects of the strip are a few per cent
(the box at B = 2 m, T = 1 m gives the 2-D table of shared/reference/README.md section 4
to within 3 % in a' and 5 % in b'). Prints the coefficients.csv columns.

    pip install capytaine
    python3 scripts/bem_section.py --shape circle --breadth 2 --omega 1.8793 2.5057 3.1321
    python3 scripts/bem_section.py --shape circle --breadth 2 --draft 4 --omega 2.5057
"""
import argparse
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", choices=["box", "circle"], required=True)
    ap.add_argument("--breadth", type=float, required=True, help="B (m); a circle's diameter")
    ap.add_argument("--draft", type=float,
                    help="T (m) of a box, or a circle's keel depth: B/2 or more than B [B/2]")
    ap.add_argument("--length", type=float, default=40.0, help="strip length (m) [40]")
    ap.add_argument("--panel", type=float, default=0.25, help="panel size (m) [0.25]")
    ap.add_argument("--rho", type=float, default=1000.0)
    ap.add_argument("--g", type=float, default=9.81)
    ap.add_argument("--omega", type=float, nargs="+", required=True, help="rad/s")
    a = ap.parse_args()
    draft = a.draft if a.draft is not None else 0.5 * a.breadth
    for key, v in [("--breadth", a.breadth), ("--draft", draft), ("--length", a.length),
                   ("--panel", a.panel)] + [("--omega", w) for w in a.omega]:
        if not v > 0:
            sys.exit(f"{key} must be positive, got {v}")
    submerged = a.shape == "circle" and draft > 0.5 * a.breadth + 1e-9
    if submerged and draft <= a.breadth:
        sys.exit("--draft: a circle is centred on the waterline (draft B/2) or submerged "
                 f"(draft above B = {a.breadth}), got {draft}")

    # Capytaine logs through the root logger, to standard output unless a handler is
    # already set; its messages must not end up in the CSV this script prints.
    import logging
    logging.basicConfig(stream=sys.stderr, level=logging.WARNING)
    import capytaine as cpt

    n = lambda s: max(1, int(round(s / a.panel)))
    if a.shape == "box":
        mesh = cpt.mesh_parallelepiped(
            size=(a.length, a.breadth, draft), center=(0.0, 0.0, -0.5 * draft),
            resolution=(n(a.length), n(a.breadth), n(draft)), missing_sides={"top"})
    else:
        r = 0.5 * a.breadth
        mesh = cpt.mesh_horizontal_cylinder(
            length=a.length, radius=r, center=(0.0, 0.0, r - draft),
            resolution=(n(r), n(np.pi * 2 * r), n(a.length)))
        if not submerged:
            mesh = mesh.immersed_part()
    # a submerged body has no irregular frequencies, so no lid
    lid = None if submerged else mesh.generate_lid(z=-0.01 * draft)
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(only=["Heave"]), lid_mesh=lid)
    solver = cpt.BEMSolver()
    what = f"box B = {a.breadth} m, T = {draft} m" if a.shape == "box" else \
        f"circle of diameter {a.breadth} m submerged, keel {draft} m deep" if submerged else \
        f"circle of diameter {a.breadth} m centred on the waterline"
    print(f"# Heave of a 2-D section ({what}), per metre of length, deep water, rho = {a.rho}, "
          f"g = {a.g}: Capytaine {cpt.__version__}, a {a.length} m strip of {mesh.nb_faces} "
          f"panels of about {a.panel} m" + ("." if submerged else " with an irregular-frequency lid."))
    print("# written by scripts/bem_section.py")
    print("mode_r,mode_s,omega,added_mass,damping,added_mass_spread,damping_spread")
    for w in a.omega:
        pb = cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=w,
                                  water_depth=np.inf, rho=a.rho, g=a.g)
        res = solver.solve(pb, keep_details=False)
        am = float(res.added_masses["Heave"]) / a.length
        bd = float(res.radiation_dampings["Heave"]) / a.length
        print(f"heave,heave,{w:.6f},{am:.4f},{bd:.4f},0,0")


if __name__ == "__main__":
    main()
