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
toward -y by a tilt of 120 deg about world x, the hand above the bottle: the mouth ends 4 cm
upstream (+y) of the cup axis and 5 cm above its rim; the bottle starts upright, its mouth
8 cm further upstream and 5 cm higher, and reaches the pouring point during the first 60 deg
of the tilt (as sim/src/pour.rs does).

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
POUR_OFFSET = 0.04                         # mouth upstream (+y) of the cup axis
MOUTH_ABOVE_RIM = 0.05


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
pre_grasp = (tuple(p - 0.10 * a for p, a in zip(grasp[0], approach)), SIDE)
above_grasp = (add(grasp[0], (0, 0, 0.12)), SIDE)
rim = add(CUP, (0, 0, 0.045))
mouth_final = add(rim, (0, POUR_OFFSET, MOUTH_ABOVE_RIM))
mouth_start = add(mouth_final, (0, 0.08, 0.05))
pre_pour = (tcp_for_mouth(mouth_start, SIDE), SIDE)
home = (HOME, DOWN)


def pour_rows(reverse):
    rows, n = [], round(2.0 * HZ)
    for k in range(n + 1):
        s = minjerk(k / n)
        angle = TILT_DEG * s
        travel = min(abs(angle) / 60.0, 1.0)
        mouth = tuple(a + (b - a) * travel for a, b in zip(mouth_start, mouth_final))
        q = qmul(rot_x(angle), SIDE)
        rows.append((k / HZ, tcp_for_mouth(mouth, q), q))
    if reverse:
        rows = [(i / HZ, p, q) for i, (_, p, q) in enumerate(rows[::-1])]
    return rows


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
