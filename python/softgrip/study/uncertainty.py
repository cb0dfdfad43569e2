"""Random fingers and wrong controller models: the uncertainty of the robustness campaigns.

One definition for the random-finger campaign of docs/control.md (tests/python/
test_adaptation_scaling.py, bench/adaptation_campaign.py) and the default ranges of
``softgrip sweep`` studies (docs/sweep.md): lengths 50-90 mm, masses 10-30 g, K 0.04-0.10
N m/rad, D 2-5 mN m s/rad, alpha 0.05-0.09 N m/bar, valve lags 20-80 ms; the controller's
estimate is the true finger with masses, K and D scaled (lengths, alpha and gravity known).
"""

from __future__ import annotations

import numpy as np

from ..finger.model import Finger

__all__ = ["FINGER_RANGES", "VALVE_LAG_RANGE", "random_finger", "scaled_estimate"]

#: Uniform ranges per segment of the random fingers [SI units, alpha in N m/bar].
FINGER_RANGES: dict[str, tuple[float, float]] = {
    "lengths": (0.05, 0.09), "masses": (0.010, 0.030), "stiffness": (0.04, 0.10),
    "damping": (0.002, 0.005), "alpha": (0.05, 0.09),
}
#: Uniform range of the valve lag (the virtual rig's ``time_constant``) per segment [s].
VALVE_LAG_RANGE: tuple[float, float] = (0.02, 0.08)

#: The parameters the estimate error scales: the ones the adaptive controller estimates.
ESTIMATED = ("masses", "stiffness", "damping")


def random_finger(rng: np.random.Generator, n: int = 2) -> tuple[Finger, list[float]]:
    """A finger drawn uniformly from :data:`FINGER_RANGES` (hanging, gravity along +y) and its
    valve lags [s]. The draw order (each field for all segments, then the lags) is part of the
    definition: the campaigns' numbers depend on it."""
    fields = {k: list(rng.uniform(lo, hi, n)) for k, (lo, hi) in FINGER_RANGES.items()}
    finger = Finger(**fields, gravity=[0.0, 9.81])
    return finger, list(rng.uniform(*VALVE_LAG_RANGE, n))


def scaled_estimate(finger: Finger, scale: float = 1.0, **per_field: float) -> Finger:
    """The controller's model: masses, stiffness and damping x ``scale`` (e.g. 0.7 = 30 % low),
    each further x ``per_field[name]`` if given (masses, stiffness, damping, alpha)."""
    unknown = set(per_field) - set(ESTIMATED) - {"alpha"}
    if unknown:
        raise ValueError(f"estimate: unknown field(s) {sorted(unknown)}; expected {list(ESTIMATED) + ['alpha']}")
    changes = {}
    for name in ESTIMATED + ("alpha",):
        k = (scale if name in ESTIMATED else 1.0) * per_field.get(name, 1.0)
        if k != 1.0:
            changes[name] = list(k * np.asarray(getattr(finger, name), dtype=float))
    return finger.replace(**changes) if changes else finger
