"""Chapter 6's setting, shared by its chapter (``chapter6``) and its load-rejection numbers
(``chapter6_load``): the truth's compliance, the estimates at 70 %, the tip force and its
window, the camera, the run's length, and the fingers and start angles the runs use."""

from __future__ import annotations

import numpy as np

from ..finger.model import Finger

COMPLIANCE = (2.0, 3.0)        # base, junction [rad/(N m)]: the truth of this chapter
ESTIMATE_SCALE = 0.7           # the thesis: estimates at 70 % of the actual quantities
FORCE = (0.2, 0.0)             # [N], the thesis's 0.2 N (direction: ours, +x)
FORCE_WINDOW = (5.0, 15.0)     # [s], dashed on the plots
DURATION, TRANSIENT = 20.0, 2.0
P_MAX = 2.0
CAMERA = {"enabled": True, "rate": 60.0, "latency": 0.025, "noise": 2e-4}
#: The delay of the rig's flex chain (its default first-order 30 Hz low-pass, 1 / (2 pi f_c)):
#: the adaptive controller's `angle_lag`, matching a camera sample to the angles it was taken at.
FLEX_DELAY = 1.0 / (2 * np.pi * 30.0)


def scaled_estimate(finger: Finger, k: float = ESTIMATE_SCALE) -> Finger:
    """Lengths, masses, stiffness, damping and alpha all at k of the truth."""
    s = lambda v: list(k * np.asarray(v, float))
    return finger.replace(lengths=s(finger.lengths), masses=s(finger.masses),
                          stiffness=s(finger.stiffness), damping=s(finger.damping),
                          alpha=s(finger.alpha))


def random_finger(rng: np.random.Generator) -> Finger:
    """A two-segment finger unlike the thesis's (lengths 50-90 mm, masses 10-30 g, K, D,
    alpha in ranges around Table 3.2): docs/control.md's random fingers are the first three of
    ``np.random.default_rng(3)``."""
    return Finger(
        lengths=list(rng.uniform(0.05, 0.09, 2)), masses=list(rng.uniform(0.010, 0.030, 2)),
        stiffness=list(rng.uniform(0.04, 0.10, 2)), damping=list(rng.uniform(0.002, 0.005, 2)),
        alpha=list(rng.uniform(0.05, 0.09, 2)), gravity=[0.0, 9.81])


def start_angles(finger: Finger, reference):
    """Bending angles whose tip is the reference's start (inverse kinematics, q >= 0)."""
    from ..tip.inverse_kinematics import inverse_kinematics
    x0 = reference.at(0.0)[0]
    return np.asarray(inverse_kinematics(finger, x0, p_max=P_MAX).q)
