"""Inverse kinematics and static equilibria of the unidirectional PCC finger (docs/kinematics.md).

The chambers push one way, so the bending angles are q >= 0. A tip is

- *kinematically reachable* when some q in [0, q_upper]^n puts the PCC tip there, and
- *statically reachable* (``p_max`` given) when moreover the pressures that hold q at rest,
  p(q) = (K q + G(q)) / alpha (the static equilibrium of eq. 3-19, K q + G(q) = alpha .* p),
  lie in [0, p_max]^n.

An unreachable tip is not an error: :func:`inverse_kinematics` returns the *nearest* reachable
tip, nearest in the Euclidean distance in the base-frame plane, with the distance. It is found
by local optimisation from the samples of a dense grid of reachable angles nearest the target
(the global minimum is not guaranteed; the tests compare it with a brute-force grid search).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

import numpy as np
from scipy import optimize

__all__ = ["IKResult", "Reach", "inverse_kinematics", "static_angles", "holding_pressures",
           "gravity_torque_jacobian"]

#: Default upper bound on a bending angle when no pressure limit bounds it: one full turn.
DEFAULT_Q_UPPER = 2 * np.pi
#: A tip closer than this to the target counts as reached [m].
REACH_TOLERANCE = 1e-9


@dataclass
class IKResult:
    """The angles found for a target tip.

    ``status`` is ``"reachable"`` (``tip`` equals the target to ``REACH_TOLERANCE``) or
    ``"unreachable"`` (``tip`` is the nearest reachable tip, ``distance`` > 0 its distance [m]).
    ``pressures`` are the holding pressures p(q) [bar].
    """

    q: np.ndarray
    status: str
    tip: np.ndarray
    distance: float
    pressures: np.ndarray

    @property
    def reachable(self) -> bool:
        return self.status == "reachable"


def gravity_torque_jacobian(finger, q, h: float = 1e-6) -> np.ndarray:
    """dG/dq [N m/rad] by central differences (error ~h^2, far below what it is used for:
    Newton steps and constraint gradients)."""
    q = np.asarray(q, dtype=float)
    cols = []
    for j in range(q.size):
        e = np.zeros_like(q)
        e[j] = h
        cols.append((finger.gravity_torque(q + e) - finger.gravity_torque(q - e)) / (2 * h))
    return np.column_stack(cols)


def holding_pressures(finger, q) -> np.ndarray:
    """The pressures [bar] that hold q at rest: (K q + G(q)) / alpha."""
    q = np.asarray(q, dtype=float)
    return (finger.stiffness * q + finger.gravity_torque(q)) / finger.alpha


def static_angles(finger, p, q_guess=None) -> np.ndarray:
    """The equilibrium angles at constant pressures p [bar]: the root of K q + G(q) = alpha .* p.

    Newton's method from alpha p / K (the answer without gravity), each step halved until the
    residual falls. Raises ``ValueError`` when it does not converge. Negative angles are
    possible: gravity can bend an unpressurised segment backwards.
    """
    p = np.asarray(p, dtype=float)
    if p.shape != (finger.n,) or not np.isfinite(p).all():
        raise ValueError(f"p: expected {finger.n} finite pressures, got {p!r}")
    K, a = np.asarray(finger.stiffness), np.asarray(finger.alpha)
    q = a * p / K if q_guess is None else np.asarray(q_guess, dtype=float).copy()

    def residual(q):
        return K * q + finger.gravity_torque(q) - a * p

    r = residual(q)
    for _ in range(60):
        if np.max(np.abs(r)) <= 1e-14:
            break
        step = np.linalg.solve(np.diag(K) + gravity_torque_jacobian(finger, q), r)
        for _ in range(30):
            q_new = q - step
            r_new = residual(q_new)
            if np.linalg.norm(r_new) < np.linalg.norm(r):
                break
            step = step / 2
        else:
            break
        q, r = q_new, r_new
    if np.max(np.abs(r)) > 1e-12:
        raise ValueError(f"static_angles: no equilibrium found at p = {p} bar "
                         f"(residual {np.max(np.abs(r)):.3g} N m)")
    return q


class Reach:
    """The reachable set of a finger: a dense grid of reachable angles (the seeds) and solvers.

    Parameters
    ----------
    finger : softgrip.Finger
    p_max : float or None
        Pressure limit [bar]; None: kinematic reach only.
    q_upper : array_like or None
        Upper bound of each angle [rad]. Default: with ``p_max``, an angle no holding pressure
        in [0, p_max] can exceed ((alpha p_max + |g| sum(m) sum(L)) / K, the gravity torque
        bounded crudely); without, one full turn.
    resolution : int
        Grid points per angle for the seeds.
    """

    def __init__(self, finger, p_max: Optional[float] = None, q_upper=None, resolution: int = 61):
        self.finger, self.n = finger, finger.n
        if p_max is not None and not (np.isfinite(p_max) and p_max > 0):
            raise ValueError(f"p_max = {p_max}: expected a finite pressure > 0 bar")
        self.p_max = p_max
        if q_upper is None:
            if p_max is None:
                q_upper = np.full(self.n, DEFAULT_Q_UPPER)
            else:
                g_bound = np.linalg.norm(finger.gravity) * np.sum(finger.masses) * np.sum(finger.lengths)
                q_upper = (finger.alpha * p_max + g_bound) / finger.stiffness
        self.q_upper = np.broadcast_to(np.asarray(q_upper, dtype=float), (self.n,)).copy()
        axes = [np.linspace(0.0, u, resolution) for u in self.q_upper]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, self.n)
        keep = np.array([self.feasible(q) for q in grid])
        self.seeds = grid[keep]
        self.seed_tips = np.array([finger.tip(q) for q in self.seeds]).reshape(-1, 2)

    # ---- the set ------------------------------------------------------------------------
    def feasible(self, q, slack: float = 1e-9) -> bool:
        """q within [0, q_upper] and, with p_max, its holding pressures within [0, p_max]."""
        q = np.asarray(q, dtype=float)
        if np.any(q < -slack) or np.any(q > self.q_upper + slack):
            return False
        if self.p_max is None:
            return True
        p = holding_pressures(self.finger, q)
        return bool(np.all(p >= -slack) and np.all(p <= self.p_max + slack))

    def _constraints(self):
        """SLSQP inequality constraints c(q) >= 0: p(q) >= 0 and p_max - p(q) >= 0."""
        f = self.finger

        def c(q):
            p = holding_pressures(f, q)
            return np.concatenate([p, self.p_max - p])

        def dc(q):
            dp = (np.diag(f.stiffness) + gravity_torque_jacobian(f, q)) / np.asarray(f.alpha)[:, None]
            return np.vstack([dp, -dp])

        return [{"type": "ineq", "fun": c, "jac": dc}]

    # ---- solving ------------------------------------------------------------------------
    def nearest_seeds(self, target, k: int = 4) -> np.ndarray:
        d = np.sum((self.seed_tips - target) ** 2, axis=1)
        k = min(k, d.size)
        return self.seeds[np.argpartition(d, k - 1)[:k]] if d.size else np.empty((0, self.n))

    def _exact(self, target, start):
        f = self.finger
        sol = optimize.least_squares(lambda q: f.tip(q) - target, np.clip(start, 0, self.q_upper),
                                     jac=lambda q: f.jacobian(q), bounds=(0.0, self.q_upper),
                                     method="trf", xtol=1e-15, ftol=1e-15, gtol=1e-15)
        return sol.x

    def _nearest_static(self, target, start):
        """Local minimum of |tip(q) - target|^2 (in mm^2, for SLSQP's tolerances) over the set."""
        f = self.finger
        s = 1e3

        def obj(q):
            r = (f.tip(q) - target) * s
            return r @ r, 2 * s * f.jacobian(q).T @ r

        sol = optimize.minimize(obj, start, jac=True, method="SLSQP",
                                bounds=list(zip(np.zeros(self.n), self.q_upper)),
                                constraints=self._constraints(),
                                options={"ftol": 1e-16, "maxiter": 300})
        return sol.x

    def solve(self, target, q_guess=None) -> IKResult:
        target = np.asarray(target, dtype=float)
        if target.shape != (2,) or not np.isfinite(target).all():
            raise ValueError(f"tip: expected a finite (x, y) in metres, got {target!r}")
        starts = list(self.nearest_seeds(target))
        if q_guess is not None:
            starts.insert(0, np.asarray(q_guess, dtype=float))
        if not starts:
            raise ValueError("the reachable set is empty (p_max too small to hold q = 0 "
                             "against gravity?)")
        candidates = [q for q in (self._exact(target, q0) for q0 in starts) if self.feasible(q)]
        exact = [q for q in candidates
                 if np.linalg.norm(self.finger.tip(q) - target) <= REACH_TOLERANCE]
        if not exact and self.p_max is not None:  # the pressure limits cut the solutions off
            candidates += [q for q in (self._nearest_static(target, q0) for q0 in starts)
                           if self.feasible(q, slack=1e-7)]
        if not candidates:
            candidates = list(starts)  # the seeds themselves are reachable
        best = self._pick(target, candidates, q_guess)
        return self._result(target, best)

    def _pick(self, target, candidates, q_guess):
        d = np.array([np.linalg.norm(self.finger.tip(q) - target) for q in candidates])
        exact = np.flatnonzero(d <= REACH_TOLERANCE)
        if exact.size and q_guess is not None:  # of several exact solutions, the one near the guess
            return candidates[min(exact, key=lambda i: np.linalg.norm(candidates[i] - q_guess))]
        return candidates[int(np.argmin(d))]

    def _result(self, target, q) -> IKResult:
        q = np.clip(q, 0.0, self.q_upper)
        tip = self.finger.tip(q)
        d = float(np.linalg.norm(tip - target))
        status = "reachable" if d <= REACH_TOLERANCE else "unreachable"
        return IKResult(q=q, status=status, tip=tip, distance=0.0 if status == "reachable" else d,
                        pressures=holding_pressures(self.finger, q))


def inverse_kinematics(finger, tip, q_guess=None, p_max: Optional[float] = None,
                       q_upper: Optional[Sequence[float]] = None) -> IKResult:
    """Bending angles q >= 0 whose PCC tip is ``tip`` [m, base frame].

    With ``p_max`` [bar] the angles must also be statically reachable (holding pressures in
    [0, p_max]). Of several solutions the one nearest ``q_guess`` is returned. An unreachable
    tip gives the nearest reachable tip and its distance (``status == "unreachable"``); see the
    module docstring for what "nearest" means. For many targets build one :class:`Reach` and
    call its ``solve``.
    """
    return Reach(finger, p_max=p_max, q_upper=q_upper).solve(tip, q_guess)
