"""The 5 mm step of issue 24 item 3: "a 5 mm step inside the workspace comes within
max(2 %, 0.2 mm) of the target within 1 s, overshoot <= 10 %", judged by the plant's true tip.

The step is a step of the reference (one control period, ``cartesian.step``): no shaping.
It starts from rest at a pose the finger holds after ``T_STEP`` s of adaptation from the 70 %
estimate (chapter 6's setting, ``softgrip.experiments.chapter6_load``), towards the first of +x, -x,
+y, -y whose target the finger also holds at rest (``cartesian_numbers.holds``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import control as cartesian

STEP = 0.005          # [m]
T_STEP = 8.0          # [s] of adaptation at the start before the step
AFTER = 3.0           # [s] judged after it
DIRECTIONS = (np.array([1.0, 0.0]), np.array([-1.0, 0.0]), np.array([0.0, 1.0]), np.array([0.0, -1.0]))


def band(step: float = STEP) -> float:
    """The issue's tolerance: max(2 % of the step, 0.2 mm) [m]."""
    return max(0.02 * step, 2e-4)


@dataclass
class StepMetrics:
    entry: float         # [s] after the step until the true tip first enters the band (inf: never)
    settle: float        # [s] after which it stays inside to the end (inf: outside at the end)
    overshoot: float     # largest excursion past the target along the step, as a fraction of it
    final_offset: float  # [m] |mean error| over the last second
    final_worst: float   # [m] largest error over the last second
    rest_worst: float    # [m] largest |tip - start| over the second before the step (jitter at rest)
    direction: np.ndarray


def judge(t: np.ndarray, tip: np.ndarray, x0: np.ndarray, x1: np.ndarray, t_step: float) -> StepMetrics:
    """The metrics of a step from x0 to x1 at t_step on a true-tip trajectory (t, tip)."""
    d = (x1 - x0) / np.linalg.norm(x1 - x0)
    size = float(np.linalg.norm(x1 - x0))
    after = t >= t_step
    ta, err = t[after] - t_step, np.linalg.norm(tip[after] - x1, axis=1)
    inside = err <= band(size)
    entry = float(ta[np.argmax(inside)]) if inside.any() else float("inf")
    outside = np.nonzero(~inside)[0]
    if not len(outside):
        settle = 0.0
    elif outside[-1] + 1 < len(ta):
        settle = float(ta[outside[-1] + 1])
    else:
        settle = float("inf")
    overshoot = float(max(0.0, np.max((tip[after] - x1) @ d)) / size)
    last = t >= t[-1] - 1.0
    e_last = tip[last] - x1
    rest = (t >= t_step - 1.0) & (t < t_step)
    return StepMetrics(entry, settle, overshoot, float(np.linalg.norm(e_last.mean(axis=0))),
                       float(np.max(np.linalg.norm(e_last, axis=1))),
                       float(np.max(np.linalg.norm(tip[rest] - x0, axis=1))), d)


def target(finger, centre, holds, step: float = STEP):
    """The first of DIRECTIONS whose target the finger holds at rest with the start: (x1, d)."""
    for d in DIRECTIONS:
        x1 = centre + step * d
        if holds(finger, np.array([centre, x1])):
            return x1, d
    raise ValueError(f"no {step * 1e3:g} mm step from {np.round(centre * 1e3, 2)} mm is held at rest along +-x, +-y")


def run_step(rig, controller, finger, centre, holds, q0, step: float = STEP, t_step: float = T_STEP,
             after: float = AFTER) -> tuple[StepMetrics, cartesian.TipRunResult]:
    """Run one step on ``rig`` with ``controller`` and judge it by the rig's true tip."""
    centre = np.asarray(centre, float)
    x1, _ = target(finger, centre, holds, step)
    ref = cartesian.step(centre, x1, t_step)
    r = cartesian.simulate(rig, controller, ref, t_step + after, q0=q0)
    return judge(r.t, r.tip, centre, x1, t_step), r
