#!/usr/bin/env python3
"""Generates the pouring skill set's demonstrations, skills/NAME.csv (t,x,y,z,qw,qx,qy,qz).

These are *scripted* demonstrations, not kinesthetic recordings: each is a min-jerk path
(position lerp, orientation slerp) through hand-placed waypoints for a nominal layout —
bottle standing at (0.50, 0.20) and cup at (0.50, -0.20) on a table whose top is at z = 0.20 m,
base coordinates — sampled at 100 Hz. `hoi-bt teach` (kinesthetic teaching in the simulator)
is not built yet; when it is, it should replace this script.

Geometry (see docs/skills.md): a side grasp from the upstream side — the hand comes from +y,
its approach axis pointing -y and 30 deg down, the fingers closing along world x — with the
TCP on the bottle's axis 2 cm below its top (bottle centre + 6.5 cm). (A top grasp puts the
hand beyond the mouth: tilted, the palm hung into the cup and pressed on it.) Pouring goes
toward -y by a tilt of 120 deg about world x, the hand above the bottle: the mouth ends 3 cm
upstream (+y) of the cup axis and 4.8 cm above its rim; the bottle starts upright beside the
cup, its mouth 8 cm further upstream and 5.7 cm higher, and follows MOUTH_KNOTS, which keep it
clear of the cup and the table (scripts/pour_clearance.py).

Run from the repository root: python3 scripts/make_skill_demos.py
"""
import math

HZ = 100
TABLE = 0.20
BOTTLE = (0.50, 0.20, TABLE + 0.169 / 2)   # liquid bottle centre
CUP = (0.50, -0.20, TABLE + 0.09 / 2)      # cup centre
GRASP_DZ = 0.065                           # TCP above the bottle centre
MOUTH_ABOVE_TCP = 0.0195                   # along the bottle axis
HOME = (0.307, 0.0, 0.487)
DOWN = (0.0, 1.0, 0.0, 0.0)                # w, x, y, z: TCP z pointing down
APPROACH_DOWN_DEG = 30.0                   # side grasp: approach -y, tilted this much down
TILT_DEG = 120.0                           # about world x: the mouth tips toward -y
PRE_GRASP = 0.045                          # pre-grasp distance back along the approach
# The mouth's path during the tilt: (tilt deg, mouth upstream (+y) of the cup axis, mouth above
# the rim), m, interpolated monotonically (PCHIP) in the tilt angle. The bottle (a 6.6 x 16.9 cm
# cylinder) stays at least 1.9 cm from the cup (outer radius 4.3 cm, 9 cm high) and 2.1 cm above
# the table all along (scripts/pour_clearance.py checks it): it first tilts beside the cup, the
# mouth comes over the cup between 30 and 65 deg while the body is still high (before any liquid
# flows), then only descends, to the pouring point (3 cm upstream, 4.8 cm above the rim) at
# 120 deg, so the stream leaves a mouth that no longer moves along the pour. (The first path moved the
# mouth in a straight line to the pouring point during the first 60 deg: at 50-75 deg the
# bottle's lower side went 5 mm into the cup's upstream rim, and at 20-40 deg its bottom corner
# swung 8 mm below the table top.)
MOUTH_KNOTS = [(0, 0.11, 0.105), (30, 0.11, 0.100), (45, 0.10, 0.087), (60, 0.07, 0.075),
               (70, 0.04, 0.068), (75, 0.03, 0.065), (90, 0.03, 0.059), (105, 0.03, 0.055),
               (120, 0.03, 0.048)]
POUR_OFFSET = MOUTH_KNOTS[-1][1]
MOUTH_ABOVE_RIM = MOUTH_KNOTS[-1][2]


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def rot_x(deg):
    h = math.radians(deg) / 2
    return (math.cos(h), math.sin(h), 0.0, 0.0)


def rotate(q, v):
    w, x, y, z = qmul(qmul(q, (0.0, *v)), (q[0], -q[1], -q[2], -q[3]))
    return (x, y, z)


def slerp(a, b, s):
    dot = sum(x * y for x, y in zip(a, b))
    if dot < 0:
        b, dot = tuple(-x for x in b), -dot
    if dot > 0.9995:
        q = tuple(x + (y - x) * s for x, y in zip(a, b))
    else:
        th = math.acos(dot)
        q = tuple((math.sin((1 - s) * th) * x + math.sin(s * th) * y) / math.sin(th)
                  for x, y in zip(a, b))
    n = math.sqrt(sum(x * x for x in q))
    return tuple(x / n for x in q)


def pchip(xs, ys):
    """Monotone piecewise-cubic (Fritsch-Carlson) interpolant, flat at both ends."""
    n = len(xs)
    h = [xs[i + 1] - xs[i] for i in range(n - 1)]
    d = [(ys[i + 1] - ys[i]) / h[i] for i in range(n - 1)]
    m = [0.0] * n
    for i in range(1, n - 1):
        if d[i - 1] * d[i] > 0:
            w1, w2 = 2 * h[i] + h[i - 1], h[i] + 2 * h[i - 1]
            m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i])

    def f(x):
        i = next((k for k in range(n - 1) if x <= xs[k + 1]), n - 2)
        t = min(max((x - xs[i]) / h[i], 0.0), 1.0)
        return ((2 * t ** 3 - 3 * t ** 2 + 1) * ys[i] + (t ** 3 - 2 * t ** 2 + t) * h[i] * m[i]
                + (-2 * t ** 3 + 3 * t ** 2) * ys[i + 1] + (t ** 3 - t ** 2) * h[i] * m[i + 1])
    return f


MOUTH_Y = pchip([k[0] for k in MOUTH_KNOTS], [k[1] for k in MOUTH_KNOTS])
MOUTH_Z = pchip([k[0] for k in MOUTH_KNOTS], [k[2] for k in MOUTH_KNOTS])


def minjerk(u):
    return 10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def segments(waypoints):
    """waypoints: [(pose, seconds to reach it)], the first with 0."""
    rows, t0 = [], 0.0
    (p0, q0), _ = waypoints[0]
    rows.append((0.0, p0, q0))
    for ((p1, q1), dur) in waypoints[1:]:
        n = round(dur * HZ)
        for k in range(1, n + 1):
            s = minjerk(k / n)
            rows.append((t0 + k / HZ, tuple(a + (b - a) * s for a, b in zip(p0, p1)),
                         slerp(q0, q1, s)))
        t0 += n / HZ
        p0, q0 = p1, q1
    return rows


def fmt_pose(p, q):
    return "[" + ", ".join(f"{v:.6f}" for v in (*p, *q)) + "]"


def write_waypoints(name, start, segs, comment):
    """skills/NAME.waypoints.yaml for `hoi-bt teach`: segs = [(pose, seconds, [(at, pose)])]."""
    with open(f"skills/{name}.waypoints.yaml", "w") as f:
        f.write(f"# {comment}\n# Generated by scripts/make_skill_demos.py; record with\n")
        f.write(f"#   hoi-bt teach skills/{name}.waypoints.yaml --seed 0 --out skills/taught/{name}.csv\n")
        f.write(f"start: {fmt_pose(*start)}\nsegments:\n")
        for (pose, dur, via) in segs:
            f.write(f"  - to: {fmt_pose(*pose)}\n    duration: {dur}\n")
            if via:
                f.write("    via:\n")
                for at, vp in via:
                    f.write(f"      - {{ at: {at:.6f}, pose: {fmt_pose(*vp)} }}\n")
        f.write("settle: 0.3\n")


def write(name, rows):
    with open(f"skills/{name}.csv", "w") as f:
        f.write("t,x,y,z,qw,qx,qy,qz\n")
        for t, p, q in rows:
            f.write(f"{t:.2f}," + ",".join(f"{v:.6f}" for v in (*p, *q)) + "\n")


def quat_from_matrix(m):
    """Unit quaternion (w, x, y, z) of a rotation matrix given by rows."""
    tr = m[0][0] + m[1][1] + m[2][2]
    if tr > 0:
        w = math.sqrt(1.0 + tr) / 2
        return (w, (m[2][1] - m[1][2]) / (4 * w), (m[0][2] - m[2][0]) / (4 * w),
                (m[1][0] - m[0][1]) / (4 * w))
    i = max(range(3), key=lambda k: m[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    r = math.sqrt(1.0 + m[i][i] - m[j][j] - m[k][k])
    q = [0.0, 0.0, 0.0, 0.0]
    q[0] = (m[k][j] - m[j][k]) / (2 * r)
    q[1 + i] = r / 2
    q[1 + j] = (m[j][i] + m[i][j]) / (2 * r)
    q[1 + k] = (m[k][i] + m[i][k]) / (2 * r)
    if q[0] < 0:
        q = [-v for v in q]
    return tuple(q)


def side_grasp():
    a = math.radians(APPROACH_DOWN_DEG)
    z = (0.0, -math.cos(a), -math.sin(a))          # approach
    y = (1.0, 0.0, 0.0)                            # fingers close along world x
    x = (y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0])
    return quat_from_matrix([[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]])


SIDE = side_grasp()


def tcp_for_mouth(mouth, q):
    # The bottle's axis is world z turned as the hand turned from the side grasp.
    rel = qmul(q, (SIDE[0], -SIDE[1], -SIDE[2], -SIDE[3]))
    axis = rotate(rel, (0.0, 0.0, 1.0))
    return tuple(m - MOUTH_ABOVE_TCP * a for m, a in zip(mouth, axis))


grasp = (add(BOTTLE, (0, 0, GRASP_DZ)), SIDE)
approach = rotate(SIDE, (0.0, 0.0, 1.0))
pre_grasp = (tuple(p - PRE_GRASP * a for p, a in zip(grasp[0], approach)), SIDE)
above_grasp = (add(grasp[0], (0, 0, 0.12)), SIDE)
rim = add(CUP, (0, 0, 0.045))
mouth_final = add(rim, (0, POUR_OFFSET, MOUTH_ABOVE_RIM))
mouth_start = add(rim, (0, MOUTH_KNOTS[0][1], MOUTH_KNOTS[0][2]))
pre_pour = (tcp_for_mouth(mouth_start, SIDE), SIDE)
home = (HOME, DOWN)


def pour_rows(reverse):
    rows, n = [], round(2.0 * HZ)
    for k in range(n + 1):
        s = minjerk(k / n)
        p, q = pour_pose(TILT_DEG * s)
        rows.append((k / HZ, p, q))
    if reverse:
        rows = [(i / HZ, p, q) for i, (_, p, q) in enumerate(rows[::-1])]
    return rows


def pour_pose(angle):
    mouth = add(rim, (0, MOUTH_Y(angle), MOUTH_Z(angle)))
    q = qmul(rot_x(angle), SIDE)
    return (tcp_for_mouth(mouth, q), q)


def waypoints_of(wps):
    return wps[0][0], [(pose, dur, []) for pose, dur in wps[1:]]


SEGMENTED = {
    "grab_bottle": [(home, 0), (pre_grasp, 2.0), (grasp, 1.5)],
    "move_to_cup": [(grasp, 0), (above_grasp, 1.0),
                    ((add(pre_pour[0], (0, 0, 0.05)), SIDE), 2.0), (pre_pour, 1.0)],
    "place_bottle": [(pre_pour, 0), ((add(pre_pour[0], (0, 0, 0.05)), SIDE), 1.0),
                     (above_grasp, 2.0), (grasp, 1.5)],
    "go_home": [(grasp, 0), (pre_grasp, 1.0), (home, 2.0)],
}
for name, wps in SEGMENTED.items():
    start, segs = waypoints_of(wps)
    write_waypoints(name, start, segs, f"{name}: minimum-jerk segments, at rest at each waypoint.")
angles = [10.0 * k for k in range(1, 12)]
write_waypoints("pour", pour_pose(0.0),
                [(pour_pose(TILT_DEG), 2.0, [(a / TILT_DEG, pour_pose(a)) for a in angles])],
                "pour: one 2 s tilt to 120 deg, passing a pose every 10 deg.")
write_waypoints("tilt_back", pour_pose(TILT_DEG),
                [(pour_pose(0.0), 2.0,
                  [(1.0 - a / TILT_DEG, pour_pose(a)) for a in reversed(angles)])],
                "tilt_back: the pour reversed.")

write("grab_bottle", segments([(home, 0), (pre_grasp, 2.0), (grasp, 1.5)]))
write("move_to_cup", segments([(grasp, 0), (above_grasp, 1.0),
                               ((add(pre_pour[0], (0, 0, 0.05)), SIDE), 2.0), (pre_pour, 1.0)]))
write("pour", pour_rows(False))
write("tilt_back", pour_rows(True))
write("place_bottle", segments([(pre_pour, 0), ((add(pre_pour[0], (0, 0, 0.05)), SIDE), 1.0),
                                (above_grasp, 2.0), (grasp, 1.5)]))
write("go_home", segments([(grasp, 0), (pre_grasp, 1.0), (home, 2.0)]))

# The goal offsets in the goal object's frame (printed for docs/skills.md and the trees).
cup_rel = lambda p: tuple(round(a - b, 4) for a, b in zip(p, CUP))
final_q = qmul(rot_x(TILT_DEG), SIDE)
r6 = lambda q: tuple(round(v, 6) for v in q)
print("grasp offset (bottle frame):", (0, 0, GRASP_DZ), r6(SIDE))
print("pre-pour offset (cup frame):", cup_rel(pre_pour[0]), r6(SIDE))
print("pour offset (cup frame):", cup_rel(tcp_for_mouth(mouth_final, final_q)),
      tuple(round(v, 6) for v in final_q))
