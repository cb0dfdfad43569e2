"""What the two-finger hand can carry, from the model alone (docs/control.md, "What the hand
can carry").

A pad presses on the object's side face with the normal force N it can make at its chamber
pressures; friction then carries at most mu N along the face. The hand holds an object of
mass m against a disturbance force F_dist and the path's acceleration a_max when both pads
together carry it:

    2 mu N  >=  m g + |F_dist| + m a_max         (the object's need per pad: (...) / (2 mu))

N is not the gripping spring's K_s w: it is what the finger's statics give. At constant
pressures p a finger settles where its potential

    V(q) = 1/2 q^T K q + V_gravity(q) - (alpha p)^T q - T y_tip(q) + 1/2 k_c max(0, x_tip - face)^2

is least along its loading path (the pressures raised from 0, the tip meeting the face on the
way; k_c the contact stiffness, T the weight its pad carries, pulling the tip along the face).
The minimum's penetration gives N = k_c max(0, x_tip - face). The fingers are identical and
mirrored (the thesis gripper), so both pads press alike and the object sits midway.

``capacity`` is the largest carried mass over every constant squeeze p in [0, p_max]^n; a
study's object whose need exceeds it cannot be held by any squeeze, and says so up front.

A grip-force law that caps its squeeze (``grip_force_max``: soft grippers hold fragile things)
presses with at most that cap whatever the chambers could make, so its hand carries at most
(2 mu N_max - |F_dist|) / (g + a_max): ``squeeze_max`` caps N in the balance above.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize

__all__ = ["PadSqueeze", "pad_squeeze", "carried_mass", "Capacity", "capacity", "capacity_map"]

GRAVITY = 9.81


@dataclass(frozen=True)
class PadSqueeze:
    """A finger at rest against the object's face: angles q [rad], tip [m] (base frame) and the
    normal force N [N] its pad presses with (0 when the tip does not reach the face)."""

    q: np.ndarray
    tip: np.ndarray
    normal_force: float


def _potential(finger, face, contact_stiffness):
    """V(q) and its gradient K q + G(q) - alpha p - T J_y^T + k_c pen J_x^T."""
    K, alpha = np.asarray(finger.stiffness), np.asarray(finger.alpha)
    masses, g = np.asarray(finger.masses), np.asarray(finger.gravity)

    def V(q, p, T):
        com = np.asarray(finger.centres_of_mass(q)).reshape(-1, 2)
        tip = np.asarray(finger.tip(q))
        pen = max(0.0, tip[0] - face)
        value = (0.5 * K @ (q * q) - float(np.sum(masses * (com @ g))) - (alpha * p) @ q - T * tip[1]
                 + 0.5 * contact_stiffness * pen * pen)
        J = np.asarray(finger.jacobian(q))
        grad = K * q + np.asarray(finger.gravity_torque(q)) - alpha * p - T * J[1] + contact_stiffness * pen * J[0]
        return value, grad

    return V


def _settle(V, q, p, T):
    return minimize(V, q, args=(p, T), jac=True, method="BFGS", options={"gtol": 1e-13}).x


def pad_squeeze(finger, p, face: float, tangential: float = 0.0, contact_stiffness: float = 2000.0,
                steps: int = 20, start: PadSqueeze | None = None) -> PadSqueeze:
    """The finger's rest against a face at x = ``face`` [m] (its base frame, facing the base)
    at pressures ``p`` [bar], its pad carrying ``tangential`` [N] along +y: the minimum of V
    followed from rest as the pressures and then the load rise in ``steps`` steps (so that the
    finger stays on its physical branch, not on another minimum of the same pressures), or
    from ``start`` (the same pressures' unloaded rest) as the load rises."""
    p = np.asarray(p, dtype=float)
    if p.shape != (finger.n,) or not np.isfinite(p).all():
        raise ValueError(f"p: expected {finger.n} finite pressures [bar], got {p!r}")
    if not (np.isfinite(face) and face > 0.0):
        raise ValueError(f"face: expected a distance > 0 [m] from the base, got {face!r}")
    V = _potential(finger, face, contact_stiffness)
    if start is None:
        q = np.zeros(finger.n)
        for s in np.linspace(1.0 / steps, 1.0, steps):
            q = _settle(V, q, s * p, 0.0)
    else:
        q = np.asarray(start.q, dtype=float)
    if tangential:
        for s in np.linspace(1.0 / steps, 1.0, steps if start is None else 4):
            q = _settle(V, q, p, s * tangential)
    tip = np.asarray(finger.tip(q))
    return PadSqueeze(q, tip, contact_stiffness * max(0.0, float(tip[0]) - face))


def carried_mass(finger, p, face: float, friction: float, contact_stiffness: float = 2000.0,
                 disturbance: float = 0.0, acceleration: float = 0.0, squeeze_max: float = np.inf) -> float:
    """The heaviest object [kg] two such pads hold at pressures p: the largest m with
    2 mu min(N(p, T), squeeze_max) >= m (g + a) + |F_dist|, each pad carrying
    T = (m (g + a) + |F_dist|) / 2 (squeeze_max [N]: the grip law's cap on the pads' force)."""
    if not (friction > 0.0):
        raise ValueError(f"friction: expected a coefficient > 0, got {friction!r}")
    if not (squeeze_max > 0.0):
        raise ValueError(f"squeeze_max: expected a force > 0 N (inf: no cap), got {squeeze_max!r}")
    g = GRAVITY + max(0.0, acceleration)
    rest = pad_squeeze(finger, p, face, 0.0, contact_stiffness)

    def spare(m):  # what the pads could carry beyond the need [N]
        need = m * g + abs(disturbance)
        N = pad_squeeze(finger, p, face, 0.5 * need, contact_stiffness, start=rest).normal_force
        return 2.0 * friction * min(N, squeeze_max) - need

    if spare(0.0) <= 0.0:
        return 0.0
    hi = 0.01
    while spare(hi) > 0.0:
        hi *= 2.0
        if hi > 100.0:
            raise ValueError("carried_mass: more than 100 kg; the statics have left the finger's branch")
    return brentq(spare, 0.0, hi, xtol=1e-7)


@dataclass(frozen=True)
class Capacity:
    """The largest carried mass [kg] over constant squeezes, the pressures [bar] that make it (when
    a squeeze cap binds, many do: the first on the grid that reaches it) and the pads' normal
    force there [N] (at most the cap)."""

    mass: float
    pressures: np.ndarray
    normal_force: float


def capacity(finger, p_max: float, side: float, friction: float, base_separation: float = 0.2,
             contact_stiffness: float = 2000.0, disturbance: float = 0.0, acceleration: float = 0.0,
             resolution: int = 9, squeeze_max: float = np.inf) -> Capacity:
    """The heaviest object of width ``side`` [m] the hand carries at any constant squeeze in
    [0, p_max]^n (a grid of ``resolution`` per chamber), the fingers ``base_separation`` apart,
    the pads pressing at most ``squeeze_max`` [N] each (the grip law's cap; inf: none)."""
    face = 0.5 * (base_separation - side)
    best = Capacity(0.0, np.zeros(finger.n), 0.0)
    levels = np.linspace(0.0, p_max, resolution)
    for p in np.array(np.meshgrid(*[levels] * finger.n)).reshape(finger.n, -1).T:
        m = carried_mass(finger, p, face, friction, contact_stiffness, disturbance, acceleration, squeeze_max)
        if m > best.mass * (1.0 + 1e-9):  # (a binding cap ties many squeezes: the first is kept)
            N = pad_squeeze(finger, p, face, 0.5 * (m * (GRAVITY + acceleration) + abs(disturbance)),
                            contact_stiffness).normal_force
            best = Capacity(m, p.copy(), min(N, squeeze_max))
    return best


def capacity_map(finger, p_max: float, side: float, frictions, base_separation: float = 0.2,
                 contact_stiffness: float = 2000.0, disturbance: float = 0.0, acceleration: float = 0.0,
                 resolution: int = 9, squeeze_max: float = np.inf) -> np.ndarray:
    """capacity(...).mass [kg] for each friction coefficient (the curve a mass x friction map
    is drawn over: an object is within reach below it)."""
    return np.array([capacity(finger, p_max, side, mu, base_separation, contact_stiffness, disturbance,
                              acceleration, resolution, squeeze_max).mass for mu in frictions])
