#!/usr/bin/env python3
"""Clearance of the bottle from the cup and the table along a pour demonstration.

Reads skills/pour.csv (or the CSV given), puts the notes' liquid bottle in the hand as the side
grasp holds it (TCP on the bottle's axis, 6.5 cm above its centre) and the notes' cup at the
nominal (0.50, -0.20) on the table (top z = 0.20 m), and prints per 10 rows the bottle's tilt,
its distance from the cup and its lowest point above the table, then the minima. The distance
is computed exactly in the vertical plane through both axes (both bodies are symmetric about
it, so the closest points lie in it when the bottle's axis does: the pour tilts about world x
over the cup's axis).

Run from the repository root: python3 scripts/pour_clearance.py [skills/pour.csv]
"""
import csv
import math
import sys

BOTTLE_R, BOTTLE_H = 0.033, 0.169        # CylinderSpec::liquid_bottle(): outer radius, height
CUP_R, CUP_H = 0.043, 0.09               # CylinderSpec::cup()
TABLE = 0.20
CUP = (0.50, -0.20)
GRASP_DZ = 0.065                         # TCP above the bottle centre, on its axis


def rotate(q, v):
    w, x, y, z = q
    # v' = v + 2w (u x v) + 2 u x (u x v), u = (x, y, z)
    ux = (y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0])
    uux = (y * ux[2] - z * ux[1], z * ux[0] - x * ux[2], x * ux[1] - y * ux[0])
    return tuple(v[i] + 2 * w * ux[i] + 2 * uux[i] for i in range(3))


SIDE = (0.353553, 0.612372, 0.612372, -0.353553)
# The bottle's axis in the TCP frame: world z seen from the side grasp.
AXIS_IN_TCP = rotate((SIDE[0], -SIDE[1], -SIDE[2], -SIDE[3]), (0.0, 0.0, 1.0))


def seg_dist(p, a, b):
    ax, ay = b[0] - a[0], b[1] - a[1]
    t = max(0.0, min(1.0, ((p[0] - a[0]) * ax + (p[1] - a[1]) * ay) / (ax * ax + ay * ay)))
    return math.hypot(p[0] - a[0] - t * ax, p[1] - a[1] - t * ay)


def inside(p, poly):
    sides = []
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        sides.append((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0)
    return all(sides) or not any(sides)


def distance(p_poly, q_poly):
    """Distance of two convex polygons; negative (-1) when they overlap."""
    if any(inside(p, q_poly) for p in p_poly) or any(inside(q, p_poly) for q in q_poly):
        return -1.0
    edges = lambda poly: [(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]
    return min(min(seg_dist(a, c, e), seg_dist(b, c, e), seg_dist(c, a, b), seg_dist(e, a, b))
               for a, b in edges(p_poly) for c, e in edges(q_poly))


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "skills/pour.csv"
    cup = [(CUP[1] - CUP_R, TABLE + CUP_H), (CUP[1] + CUP_R, TABLE + CUP_H),
           (CUP[1] + CUP_R, TABLE), (CUP[1] - CUP_R, TABLE)]
    worst_cup, worst_table = (math.inf, 0.0), (math.inf, 0.0)
    with open(path) as f:
        for k, row in enumerate(csv.DictReader(f)):
            p = tuple(float(row[c]) for c in "xyz")
            q = tuple(float(row[c]) for c in ("qw", "qx", "qy", "qz"))
            axis = rotate(q, AXIS_IN_TCP)
            centre = tuple(p[i] - GRASP_DZ * axis[i] for i in range(3))
            # In the (y, z) plane: the bottle's outline, a rectangle along its axis.
            a = (axis[1], axis[2])
            norm = math.hypot(*a)
            a = (a[0] / norm, a[1] / norm)
            n = (-a[1], a[0])
            c = (centre[1], centre[2])
            corners = [(c[0] + s * BOTTLE_H / 2 * a[0] + t * BOTTLE_R * n[0],
                        c[1] + s * BOTTLE_H / 2 * a[1] + t * BOTTLE_R * n[1])
                       for s, t in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
            d_cup = distance(corners, cup)
            d_table = min(z for _, z in corners) - TABLE
            tilt = math.degrees(math.acos(max(-1.0, min(1.0, axis[2]))))
            worst_cup = min(worst_cup, (d_cup, tilt))
            worst_table = min(worst_table, (d_table, tilt))
            if k % 10 == 0:
                print(f"t {row['t']} s  tilt {tilt:6.1f} deg  from cup {d_cup * 100:6.2f} cm"
                      f"  above table {d_table * 100:6.2f} cm")
    print(f"closest to the cup: {worst_cup[0] * 100:.2f} cm at {worst_cup[1]:.1f} deg; "
          f"lowest above the table: {worst_table[0] * 100:.2f} cm at {worst_table[1]:.1f} deg "
          "(-100 cm: overlapping)")


if __name__ == "__main__":
    main()
