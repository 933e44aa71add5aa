#!/usr/bin/env python3
"""Reference DMP fits and rollouts from movement_primitives 0.9.1.

Generates the demonstrations under `robot/tests/data/dmp/`, reads each one back from
its CSV (so movement_primitives sees exactly the numbers the Rust tests parse), fits a
`CartesianDMP` with the formulation hoi-robot uses by default (20 weights per dimension,
overlap 0.8, phase 0.01 at the demo's duration, alpha_y = 25, beta_y = 6.25, no
regularisation) and writes, per demonstration:

- `<demo>.csv`             the demonstration, `t,x,y,z,qw,qx,qy,qz`, 1 kHz;
- `<demo>.mp.json`         versions, parameters, the fitted weights and the rollout cases;
- `<demo>.<case>.mp.csv`   movement_primitives' open-loop rollout for each case, dt 1 ms,
                           with its default step functions (position: `rk4-cython`,
                           orientation: `cython`, semi-implicit Euler).

Usage (from the repository root):

    python3 -m venv /tmp/mpvenv
    /tmp/mpvenv/bin/pip install movement_primitives==0.9.1 numpy scipy pytransform3d
    /tmp/mpvenv/bin/python robot/reference/mp_reference.py

The committed outputs were made with the versions recorded in each `.mp.json`.
"""

import json
import math
import os
from importlib.metadata import version

import numpy as np
import pytransform3d.rotations as pr
from movement_primitives.dmp import CartesianDMP
from movement_primitives.dmp._cartesian_dmp import DEFAULT_CARTESIAN_DMP_STEP_FUNCTION
from movement_primitives.dmp._dmp import DEFAULT_DMP_STEP_FUNCTION

OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "dmp")
N_WEIGHTS_PER_DIM = 20
DT = 0.001
HEADER = "t,x,y,z,qw,qx,qy,qz"

# The TCP orientation at the Panda's home pose: pointing down, R = diag(1, -1, -1).
HOME_Q = np.array([0.0, 1.0, 0.0, 0.0])


def min_jerk(s):
    """Minimum-jerk time scaling 10 s^3 - 15 s^4 + 6 s^5 of s in [0, 1]."""
    return 10.0 * s**3 - 15.0 * s**4 + 6.0 * s**5


def bump(s):
    """A smooth bump, 0 with zero slope at both ends, 1 at s = 0.5."""
    return 16.0 * s**2 * (1.0 - s) ** 2


def q_axis_angle(axis, angle):
    axis = np.asarray(axis, dtype=float)
    return pr.quaternion_from_axis_angle(np.hstack((axis / np.linalg.norm(axis), (angle,))))


def demo_reach():
    """1 s minimum-jerk reach with an 8 cm via-point bump in z and a 100 deg tilt about y."""
    t = np.linspace(0.0, 1.0, 1001)
    s = min_jerk(t / t[-1])
    p0 = np.array([0.40, -0.10, 0.30])
    p1 = np.array([0.55, 0.15, 0.25])
    pos = p0 + s[:, None] * (p1 - p0)
    pos[:, 2] += 0.08 * bump(s)
    quats = np.array([pr.concatenate_quaternions(q_axis_angle([0, 1, 0], math.radians(100.0) * si), HOME_Q) for si in s])
    return t, pos, quats


def demo_flat_bump():
    """1 s, net +1 mm in z with an 80 mm bump on the way (g - y0 ~ 0); fixed orientation."""
    t = np.linspace(0.0, 1.0, 1001)
    s = min_jerk(t / t[-1])
    pos = np.tile(np.array([0.45, 0.0, 0.20]), (len(t), 1))
    pos[:, 2] += 0.001 * s + 0.08 * bump(s)
    quats = np.tile(HOME_Q, (len(t), 1))
    return t, pos, quats


def demo_pour_tilt():
    """2 s orientation demo: a 120 deg pouring tilt about x with a 20 deg wobble about z
    (not a geodesic), small position arc."""
    t = np.linspace(0.0, 2.0, 2001)
    s = min_jerk(t / t[-1])
    pos = np.column_stack((0.50 + 0.02 * s, 0.05 + 0.01 * np.sin(math.pi * s), 0.35 + 0.03 * bump(s)))
    quats = []
    for si in s:
        tilt = q_axis_angle([1, 0, 0], math.radians(120.0) * si)
        wobble = q_axis_angle([0, 0, 1], math.radians(20.0) * bump(si))
        quats.append(pr.concatenate_quaternions(wobble, pr.concatenate_quaternions(tilt, HOME_Q)))
    return t, pos, np.array(quats)


def write_demo(path, t, pos, quats):
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for i in range(len(t)):
            f.write(",".join(repr(float(v)) for v in (t[i], *pos[i], *quats[i])) + "\n")


def read_demo(path):
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return data[:, 0], data[:, 1:]


def rotate_world(q, axis, angle_deg):
    return pr.concatenate_quaternions(q_axis_angle(axis, math.radians(angle_deg)), q)


def rollout(t_demo, y_demo, start=None, goal=None, duration=None, smooth_scaling=False):
    duration_demo = t_demo[-1] - t_demo[0]
    dmp = CartesianDMP(
        execution_time=duration_demo, dt=DT, n_weights_per_dim=N_WEIGHTS_PER_DIM, int_dt=DT,
        smooth_scaling=smooth_scaling)
    dmp.imitate(t_demo, y_demo)
    weights_pos = dmp.forcing_term_pos.weights_.copy()
    weights_rot = dmp.forcing_term_rot.weights_.copy()
    start = y_demo[0] if start is None else start
    goal = y_demo[-1] if goal is None else goal
    dmp.configure(start_y=np.asarray(start, dtype=float), goal_y=np.asarray(goal, dtype=float))
    if duration is not None:
        dmp.execution_time_ = duration
    t, y = dmp.open_loop()
    return weights_pos, weights_rot, t, y


def write_rollout(path, t, y):
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for i in range(len(t)):
            f.write(",".join("%.12g" % v for v in (t[i], *y[i])) + "\n")


def main():
    os.makedirs(OUT_DIR, exist_ok=True)
    demos = {"reach": demo_reach, "flat_bump": demo_flat_bump, "pour_tilt": demo_pour_tilt}
    for name, make in demos.items():
        demo_path = os.path.join(OUT_DIR, f"{name}.csv")
        write_demo(demo_path, *make())
        t_demo, y_demo = read_demo(demo_path)
        start, goal = y_demo[0], y_demo[-1]
        duration = t_demo[-1] - t_demo[0]
        cases = {"reproduce": {}}
        if name == "flat_bump":
            cases["goal_50mm"] = {"goal": np.hstack((goal[:3] + [0.0, 0.0, 0.05], goal[3:]))}
        else:
            cases["new_goal"] = {"goal": np.hstack((goal[:3] + [0.05, 0.10, -0.05], rotate_world(goal[3:], [0, 0, 1], 30.0)))}
            cases["new_start"] = {"start": np.hstack((start[:3] + [-0.03, 0.02, 0.04], rotate_world(start[3:], [1, 0, 0], 15.0)))}
            cases["slow"] = {"duration": 2.0 * duration}
        if name == "reach":
            # The optional Pastor et al. (2009) scaling, to check that option too.
            cases["new_goal_smooth"] = dict(cases["new_goal"], smooth_scaling=True)
        meta = {
            "generator": "robot/reference/mp_reference.py",
            "versions": {p: version(p) for p in ("movement_primitives", "numpy", "pytransform3d")},
            "step_functions": {"position": DEFAULT_DMP_STEP_FUNCTION, "orientation": DEFAULT_CARTESIAN_DMP_STEP_FUNCTION},
            "n_weights_per_dim": N_WEIGHTS_PER_DIM,
            "dt": DT,
            "demo": f"{name}.csv",
            "cases": {},
        }
        for case, params in cases.items():
            w_pos, w_rot, t, y = rollout(t_demo, y_demo, **params)
            smooth = params.get("smooth_scaling", False)
            if not smooth:
                meta["weights_position"] = w_pos.tolist()
                meta["weights_orientation"] = w_rot.tolist()
            rollout_file = f"{name}.{case}.mp.csv"
            write_rollout(os.path.join(OUT_DIR, rollout_file), t, y)
            meta["cases"][case] = {
                "start": [float(v) for v in params.get("start", start)],
                "goal": [float(v) for v in params.get("goal", goal)],
                "duration": float(params.get("duration", duration)),
                "smooth_scaling": smooth,
                "rollout": rollout_file,
            }
            if smooth:
                # Smooth scaling changes the target forces, hence the weights.
                meta["cases"][case]["weights_position"] = w_pos.tolist()
                meta["cases"][case]["weights_orientation"] = w_rot.tolist()
        with open(os.path.join(OUT_DIR, f"{name}.mp.json"), "w") as f:
            json.dump(meta, f, indent=1)
            f.write("\n")
        print(name, "written")


if __name__ == "__main__":
    main()
