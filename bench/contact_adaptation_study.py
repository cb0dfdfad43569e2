"""Adaptation in contact against PID, paired draws (docs/control.md, "Adaptation in contact").

For each contact case (a foam wall, a stiff wall, the load cell face) and each draw: a finger
(the thesis finger or one drawn from softgrip.study.uncertainty's ranges), valve lags uniform in
20-80 ms, an estimate of masses, stiffness and damping scaled uniformly in 0.7-1.3, a wall
placed where the finger's tip is at q = (0.85, 0.85) rad, so that the chapter-5 constrained
reference q_d = 0.7 + 0.3 sin 2t presses into it for part of each cycle. Every controller runs
the same draw (the same rig seed): PID at the Table 4.2 gains and the adaptive-sliding
controller's variants. Printed per case and controller: in how many draws its RMSE (both
segments, t >= 5 s) is at most PID's, the median and worst ratio to PID.

Run: python bench/contact_adaptation_study.py [--draws 50] [--seed 3] [--cases foam,stiff,load_cell]
"""
import argparse

import numpy as np

import softgrip
from softgrip import _core
from softgrip.finger import control, references
from softgrip.study.uncertainty import random_finger, scaled_estimate

DURATION, TRANSIENT, P_MAX = 20.0, 5.0, 3.0
WALL_AT = (0.85, 0.85)  # rad: the tip touches the wall's surface here

CONTROLLERS = {
    "thesis (Table 4.1)": dict(preset="thesis"),
    "normalised (contact guard 0.3)": dict(preset="normalised"),
    "normalised, no contact guard": dict(preset="normalised", contact_residual=0.0),
    "normalised, composite_weight 0": dict(preset="normalised", composite_weight=0.0),
}


def wall(finger, case):
    """The contact's table for the virtual rig: its face through the tip at WALL_AT, facing
    the finger along -x (the direction the tip moves as the finger bends)."""
    x = float(finger.tip(np.array(WALL_AT))[0])
    if case == "foam":
        return {"obstacle": {"point": [x, 0.0], "normal": [-1.0, 0.0], "stiffness": 20.0, "damping": 0.1}}
    if case == "stiff":
        return {"obstacle": {"point": [x, 0.0], "normal": [-1.0, 0.0], "stiffness": 2000.0, "damping": 2.0}}
    if case == "load_cell":
        return {"load_cell": {"enabled": True, "point": [x, 0.0], "normal": [-1.0, 0.0]}}
    raise ValueError(f"unknown case {case!r}; expected foam, stiff, load_cell")


def rmse(finger, lags, case, controller, seed):
    cfg = dict({"seed": seed, "time_constant": lags, "p_max": P_MAX}, **wall(finger, case))
    rig = _core.VirtualRig(finger, cfg)
    res = control.simulate_closed_loop(rig, controller, references.thesis_adaptive_constrained(), DURATION)
    e = res.error[res.t >= TRANSIENT]
    return float(np.sqrt(np.mean(e ** 2)))


def draw(rng, i):
    """(finger, valve lags [s], estimate scale) of draw i: the thesis finger every fifth draw."""
    finger = softgrip.Finger.thesis() if i % 5 == 0 else random_finger(rng)[0]
    lags = list(rng.uniform(0.02, 0.08, 2))
    return finger, lags, float(rng.uniform(0.7, 1.3))


def study(case, draws, seed):
    rng = np.random.default_rng(seed)
    rows = []  # per draw: PID's RMSE, then each adaptive variant's
    for i in range(draws):
        finger, lags, k = draw(rng, i)
        est = scaled_estimate(finger, k)
        row = [rmse(finger, lags, case, control.PidController(est, p_max=P_MAX), 1000 + i)]
        for gains in CONTROLLERS.values():
            row.append(rmse(finger, lags, case, control.AdaptiveSlidingController(est, p_max=P_MAX, **gains), 1000 + i))
        rows.append(row)
    return np.array(rows)


def report(case, rows):
    pid = rows[:, 0]
    print(f"{case}: {len(rows)} draws, PID RMSE median {np.median(pid):.4f} rad")
    for j, name in enumerate(CONTROLLERS, start=1):
        ratio = rows[:, j] / pid
        print(f"  {name:32s} <= PID in {np.sum(ratio <= 1.0):3d}/{len(rows)}  ratio median {np.median(ratio):.2f} "
              f"worst {ratio.max():.2f}  RMSE median {np.median(rows[:, j]):.4f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=50)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--cases", default="foam,stiff,load_cell")
    a = ap.parse_args()
    for case in a.cases.split(","):
        report(case, study(case, a.draws, a.seed))
