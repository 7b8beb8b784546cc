#!/usr/bin/env python3
"""Potential-flow heave added mass and damping per metre of a 2-D section, for the
`[reference]` CSV of a section case.

The section (a box B x T, optionally with rounded bilges of radius r, a circle of diameter B centred on the waterline, or a circle
submerged with its keel at depth T > B) is
modelled as a long strip (default 40 m) with Capytaine's 3-D panel method in infinite
depth, with an irregular-frequency lid; the end effects of the strip are a few per cent
(the box at B = 2 m, T = 1 m gives the 2-D table of shared/reference/README.md section 4
to within 3 % in a' and 5 % in b'). Prints the coefficients.csv columns.

    pip install capytaine
    python3 scripts/bem_section.py --shape circle --breadth 2 --omega 1.8793 2.5057 3.1321
    python3 scripts/bem_section.py --shape circle --breadth 2 --draft 4 --omega 2.5057
    python3 scripts/bem_section.py --shape box --breadth 2 --draft 1 --bilge-radius 0.5 --omega 2.5057
"""
import argparse
import sys

import numpy as np


def wet_profile(breadth, draft, radius, panel):
    """(y, z) points of the wetted section from (B/2, 0) down the side, round the bilge,
    across the keel and up to (-B/2, 0), about `panel` apart."""
    b = 0.5 * breadth
    pts = []

    def line(p, q):
        k = max(1, int(round(np.hypot(q[0] - p[0], q[1] - p[1]) / panel)))
        pts.extend((p[0] + (q[0] - p[0]) * i / k, p[1] + (q[1] - p[1]) * i / k) for i in range(k))

    def arc(yc, zc, t0, t1):
        k = max(1, int(round(radius * abs(t1 - t0) / panel)))
        pts.extend((yc + radius * np.cos(t0 + (t1 - t0) * i / k),
                    zc + radius * np.sin(t0 + (t1 - t0) * i / k)) for i in range(k))

    line((b, 0.0), (b, radius - draft))
    arc(b - radius, radius - draft, 0.0, -0.5 * np.pi)
    line((b - radius, -draft), (radius - b, -draft))
    arc(radius - b, radius - draft, -0.5 * np.pi, -np.pi)
    line((-b, radius - draft), (-b, 0.0))
    pts.append((-b, 0.0))
    return np.array(pts)


def rounded_box_strip(cpt, breadth, draft, radius, length, panel):
    """The wetted surface of a strip of the rounded-bilge box section along x: the
    section swept over the length, closed at both ends by fans of triangles."""
    prof = wet_profile(breadth, draft, radius, panel)
    m = len(prof)
    nx = max(1, int(round(length / panel)))
    xs = np.linspace(-0.5 * length, 0.5 * length, nx + 1)
    verts = [(x, y, z) for x in xs for (y, z) in prof]
    faces = [(j * m + i, j * m + i + 1, (j + 1) * m + i + 1, (j + 1) * m + i)
             for j in range(nx) for i in range(m - 1)]
    for x, flip in ((xs[0], False), (xs[-1], True)):
        centre = len(verts)
        verts.append((x, 0.0, -0.5 * draft))
        first = len(verts)
        verts.extend((x, y, z) for (y, z) in prof)
        for i in range(m - 1):
            f = (centre, first + i + 1, first + i, first + i)
            faces.append(f[::-1] if flip else f)
    verts, faces = np.array(verts), np.array(faces)
    mesh = cpt.Mesh(verts, faces)
    outward = np.einsum("ij,ij->i", mesh.faces_normals,
                        mesh.faces_centers - np.array([0.0, 0.0, -0.5 * draft]))
    if np.mean(outward > 0) < 0.5:
        mesh = cpt.Mesh(verts, faces[:, ::-1])
        outward = -outward
    if not np.all(outward > 0):
        sys.exit("rounded_box_strip: the panels' normals do not all point out of the hull")
    return mesh


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shape", choices=["box", "circle"], required=True)
    ap.add_argument("--breadth", type=float, required=True, help="B (m); a circle's diameter")
    ap.add_argument("--draft", type=float,
                    help="T (m) of a box, or a circle's keel depth: B/2 or more than B [B/2]")
    ap.add_argument("--bilge-radius", type=float, default=0.0,
                    help="radius r (m) of a box's rounded bilges, at most B/2 and T [0: sharp]")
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
    r_bilge = a.bilge_radius
    if not (r_bilge >= 0 and r_bilge <= min(0.5 * a.breadth, draft) + 1e-12):
        sys.exit(f"--bilge-radius must lie in [0, min(B/2, T)] = [0, {min(0.5 * a.breadth, draft)}], "
                 f"got {r_bilge}")
    if r_bilge > 0 and a.shape != "box":
        sys.exit("--bilge-radius: only a box section has bilges")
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
    if a.shape == "box" and r_bilge > 0:
        mesh = rounded_box_strip(cpt, a.breadth, draft, r_bilge, a.length, a.panel)
    elif a.shape == "box":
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
    bilge = f", bilge radius {r_bilge} m" if r_bilge > 0 else ""
    what = f"box B = {a.breadth} m, T = {draft} m{bilge}" if a.shape == "box" else \
        f"circle of diameter {a.breadth} m submerged, keel {draft} m deep" if submerged else \
        f"circle of diameter {a.breadth} m centred on the waterline"
    print(f"# Heave of a 2-D section ({what}), per metre of length, deep water, rho = {a.rho}, "
          f"g = {a.g}: Capytaine {cpt.__version__}, a {a.length} m strip of {mesh.nb_faces} "
          f"panels of about {a.panel} m" + ("." if submerged else " with an irregular-frequency lid."))
    print("# written by scripts/bem_section.py")
    # the hull and water these values belong to, which `check` and `sweep` compare with
    # the case that names this file
    record = [f'hull.section = "{a.shape}"', f"hull.breadth = {a.breadth}", f"hull.draft = {draft}"]
    if a.shape == "box":
        record.append(f"hull.bilge_radius = {r_bilge}")
    # the strip is in deep water, which `check` compares with every job's tank depth
    record += [f"water.density = {a.rho}", f"water.gravity = {a.g}", "radiation.depth = inf"]
    print(f"# reference for: {{ {', '.join(record)} }}")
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
