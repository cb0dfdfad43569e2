"""A fingertip reference that leaves the finger's reach, said plainly (docs/kinematics.md,
"Out of reach").

A reference point outside the static workspace (the tips the finger holds at rest with
pressures in [0, p_max]) cannot be tracked by any controller. :func:`reachable_reference`
samples the reference, replaces each such point by the nearest reachable tip (static inverse
kinematics, :class:`softgrip.tip.inverse_kinematics.Reach`, each sample starting from the previous
one's angles), marks it, and gives the reachable path as a tip reference to run instead.
:func:`tip_rmse` then reports a run's RMSE against both paths and the share of the run the
printed path was out of reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scipy import optimize

from .control import TipReference, TipRunResult, spline
from ..finger.compliance import deflected_tips
from .inverse_kinematics import Reach, inverse_kinematics
from .workspace import LEAVE_TOLERANCE

__all__ = ["ProjectedReference", "reachable_reference", "tip_rmse", "mark_projected", "projected_rows",
           "LoadedHold", "hold_under_load"]


@dataclass
class ProjectedReference:
    """The printed reference sampled at ``t`` [s], its reachable copy, and which samples moved."""

    t: np.ndarray
    printed: np.ndarray    # (k, 2) [m]
    reachable: np.ndarray  # (k, 2) [m]: printed where in reach, else the nearest reachable tip
    projected: np.ndarray  # (k,) bool: this sample was out of reach
    distance: np.ndarray   # (k,) [m]: how far out of reach (0 inside)
    reference: TipReference  # a natural spline through ``reachable``: run this one

    def to_dataframe(self):
        """The reference as a DataFrame laid out as ``softgrip.read_log``'s (docs/views.md):
        index ``t`` [s], ``printed_x, printed_y, reachable_x, reachable_y`` [m] (finger base
        frame), ``projected`` (1: out of reach) and ``distance`` [m]; units in ``attrs``."""
        from ..rig.dataframe import series_frame

        cols = {"printed_x": self.printed[:, 0], "printed_y": self.printed[:, 1],
                "reachable_x": self.reachable[:, 0], "reachable_y": self.reachable[:, 1],
                "projected": self.projected.astype(float), "distance": self.distance}
        units = {nm: "1" if nm == "projected" else "m" for nm in cols}
        return series_frame(self.t, cols, units, source="softgrip.tip.reach.reachable_reference")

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


@dataclass
class LoadedHold:
    """Whether a compliant finger holds tip points at rest under a constant tip force."""

    q: np.ndarray          # (k, n) [rad]: the angles whose deflected tip is the point
    pressures: np.ndarray  # (k, n) [bar]: the pressures that hold them against K, G and the force
    miss: np.ndarray       # (k,) [m]: |deflected tip - point| (0 when solved)
    margin: float          # [bar] asked of the pressures inside [0, p_max]
    p_max: float           # [bar]

    @property
    def holds(self) -> np.ndarray:
        """(k,) bool: solved, q >= 0 and every pressure inside [margin, p_max - margin]."""
        p = self.pressures
        return ((self.miss < 1e-7) & np.all(self.q >= 0.0, axis=1)
                & np.all((p >= self.margin) & (p <= self.p_max - self.margin), axis=1))


def hold_under_load(finger, points, force, compliance, p_max: float, margin: float = 0.05) -> LoadedHold:
    """For each tip point (k, 2) [m]: the angles q >= 0 whose tip, deflected at the base and the
    junction by ``force`` (2,) [N] through ``compliance`` (base, junction) [rad/(N m)]
    (``softgrip.finger.compliance.deflected_tips``), is the point, and the pressures that hold them at
    rest: alpha p = K q + G(q) - J(q)^T R(b0 + b1)^T f (the force in the tip's turned frame, as
    the virtual rig applies it). Each solve starts from the previous point's angles."""
    pts = np.atleast_2d(np.asarray(points, float))
    f = np.asarray(force, float)
    c = np.asarray(compliance, float)
    qs, ps, miss = np.empty((len(pts), finger.n)), np.empty((len(pts), finger.n)), np.empty(len(pts))
    guess = None
    for k, x in enumerate(pts):
        if guess is None:
            guess = np.asarray(inverse_kinematics(finger, x).q, float)
        res = optimize.least_squares(lambda q: deflected_tips(finger, q[None], f[None], c)[0][0] - x,
                                     guess, bounds=(-0.5, 2 * np.pi), xtol=1e-14, ftol=1e-14, gtol=1e-14)
        q = res.x
        tip, beta = deflected_tips(finger, q[None], f[None], c)
        b = float(np.sum(beta[0]))
        cb, sb = np.cos(b), np.sin(b)
        f_pcc = np.array([[cb, sb], [-sb, cb]]).T @ f  # R(b)^T f
        tau = finger.stiffness * q + finger.gravity_torque(q) - np.asarray(finger.jacobian(q)).T @ f_pcc
        qs[k], ps[k], miss[k] = q, tau / finger.alpha, np.linalg.norm(tip[0] - x)
        guess = q
    return LoadedHold(q=qs, pressures=ps, miss=miss, margin=margin, p_max=p_max)


def mark_projected(record, projected: ProjectedReference):
    """The run's record with its out-of-reach samples marked: its settings gain
    ``reference_projected``, the intervals (after, until] [s] in which the printed reference
    was replaced by the nearest reachable tip (as ``ProjectedReference.projected_at`` assigns
    times to samples), each with its largest distance [m], and the share of the record's rows
    inside them (``projected_rows`` reads the mark back)."""
    from dataclasses import replace
    flags = projected.projected
    edges = np.flatnonzero(np.diff(np.r_[0, flags.astype(int), 0]))
    t = projected.t
    intervals = [[float(t[a - 1]) if a > 0 else float(t[0]) - 1.0, float(t[b - 1]),
                  float(projected.distance[a:b].max())] for a, b in zip(edges[::2], edges[1::2])]
    settings = dict(record.settings)
    settings["reference_projected"] = {"intervals": intervals,
                                       "share": float(np.mean(projected.projected_at(record.t)))}
    return replace(record, settings=settings)


def projected_rows(record) -> np.ndarray:
    """(T,) bool: the record's rows whose reference sample was projected into reach (nearest
    sample of the projection's grid, as ``ProjectedReference.projected_at``); all False when
    the record carries no mark."""
    mark = record.settings.get("reference_projected")
    rows = np.zeros(len(record), dtype=bool)
    if not mark:
        return rows
    for a, b, _ in mark["intervals"]:
        rows |= (record.t > a) & (record.t <= b)
    return rows
