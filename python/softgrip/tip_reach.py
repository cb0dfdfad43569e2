"""A fingertip reference that leaves the finger's reach, said plainly (docs/kinematics.md,
"Out of reach").

A reference point outside the static workspace (the tips the finger holds at rest with
pressures in [0, p_max]) cannot be tracked by any controller. :func:`reachable_reference`
samples the reference, replaces each such point by the nearest reachable tip (static inverse
kinematics, :class:`softgrip.inverse_kinematics.Reach`, each sample starting from the previous
one's angles), marks it, and gives the reachable path as a tip reference to run instead.
:func:`tip_rmse` then reports a run's RMSE against both paths and the share of the run the
printed path was out of reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cartesian import TipReference, TipRunResult, spline
from .inverse_kinematics import Reach
from .workspace import LEAVE_TOLERANCE

__all__ = ["ProjectedReference", "reachable_reference", "tip_rmse"]


@dataclass
class ProjectedReference:
    """The printed reference sampled at ``t`` [s], its reachable copy, and which samples moved."""

    t: np.ndarray
    printed: np.ndarray    # (k, 2) [m]
    reachable: np.ndarray  # (k, 2) [m]: printed where in reach, else the nearest reachable tip
    projected: np.ndarray  # (k,) bool: this sample was out of reach
    distance: np.ndarray   # (k,) [m]: how far out of reach (0 inside)
    reference: TipReference  # a natural spline through ``reachable``: run this one

    def projected_at(self, t) -> np.ndarray:
        """Whether the printed reference was out of reach at times t (the nearest sample)."""
        i = np.clip(np.searchsorted(self.t, np.asarray(t, dtype=float)), 0, len(self.t) - 1)
        return self.projected[i]


def reachable_reference(finger, reference: TipReference, duration: float, p_max: float,
                        rate: float = 50.0) -> ProjectedReference:
    """``reference`` over [0, duration] s sampled at ``rate`` [Hz], every point outside the
    static workspace under [0, p_max] replaced by the nearest reachable tip."""
    if not (duration > 0 and rate > 0):
        raise ValueError(f"duration and rate must be > 0, got {duration}, {rate}")
    t = np.linspace(0.0, duration, int(round(duration * rate)) + 1)
    printed = np.array([reference.at(tt)[0] for tt in t])
    reach = Reach(finger, p_max=p_max)
    reachable, distance = np.empty_like(printed), np.empty(len(t))
    guess = None
    for k, target in enumerate(printed):
        r = reach.solve(target, guess)
        guess = r.q
        distance[k] = r.distance
        reachable[k] = target if r.distance <= LEAVE_TOLERANCE else r.tip
    projected = distance > LEAVE_TOLERANCE
    return ProjectedReference(t, printed, reachable, projected, np.where(projected, distance, 0.0),
                              spline(t, reachable))


def tip_rmse(run: TipRunResult, projected: ProjectedReference, transient: float = 0.0) -> dict:
    """RMSE [m] of the run's true tip against the printed and the reachable path (both at the
    run's own times, t >= transient), and the share of those samples out of reach."""
    keep = run.t >= transient
    t = run.t[keep]
    printed = np.column_stack([np.interp(t, projected.t, projected.printed[:, i]) for i in (0, 1)])
    reachable = np.column_stack([np.interp(t, projected.t, projected.reachable[:, i]) for i in (0, 1)])
    tip = run.tip[keep]
    rms = lambda e: float(np.sqrt(np.mean(np.sum(e ** 2, axis=1))))  # noqa: E731
    return {"printed": rms(tip - printed), "reachable": rms(tip - reachable),
            "out_of_reach": float(np.mean(projected.projected_at(t)))}
